#include "app/cli/job_options_cli.h"

namespace tessera::cli {

CliJobOptions::CliJobOptions(CLI::App& command, const JobOptions& options) {
  for (const JobOption& o : options.all()) {
    Slot& slot = slots_.emplace_back();
    slot.option = &o;
    switch (o.kind) {
      case OptionKind::kFlag:
        slot.cli = command.add_flag(o.name, slot.flag, o.help);
        break;
      case OptionKind::kList:
        slot.cli =
            command.add_option(o.name, slot.list, o.help)->delimiter(',')->allow_extra_args(false);
        break;
      case OptionKind::kPathList:  // no delimiter: a path may hold a comma
        slot.cli = command.add_option(o.name, slot.list, o.help)->type_name("PATH");
        break;
      default:
        slot.cli = command.add_option(o.name, slot.text, o.help);
        if (o.kind == OptionKind::kChoice) slot.cli->check(CLI::IsMember(o.choices));
        break;
    }
    if (o.kind == OptionKind::kInteger) slot.cli->type_name("INT");
    if (o.kind == OptionKind::kNumber) slot.cli->type_name("NUMBER");
    if (o.kind == OptionKind::kInputPath || o.kind == OptionKind::kOutputPath)
      slot.cli->type_name("PATH");
    if (o.required) slot.cli->required();
    const std::string value = o.value();
    if (o.kind != OptionKind::kFlag && !o.required && !value.empty()) slot.cli->default_str(value);
  }
}

void CliJobOptions::Apply() const {
  for (const Slot& slot : slots_) {
    if (slot.cli->count() == 0) continue;
    switch (slot.option->kind) {
      case OptionKind::kFlag:
        slot.option->assign(slot.flag ? "true" : "false");
        break;
      case OptionKind::kList:
      case OptionKind::kPathList: {
        const char* separator = slot.option->kind == OptionKind::kList ? "," : "\n";
        std::string joined;
        for (const std::string& item : slot.list)
          joined += (joined.empty() ? "" : separator) + item;
        slot.option->assign(joined);
        break;
      }
      default:
        slot.option->assign(slot.text);
    }
  }
}

}  // namespace tessera::cli
