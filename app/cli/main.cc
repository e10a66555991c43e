// `tessera`: the command line. Errors follow docs/design.md: one line `tessera: error: <where>:
// <what>` on stderr, status 2 for bad input, 1 for internal failure.
#include <malloc.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "app/cli/commands.h"
#include "core/util/error.h"
#include "tessera/git_commit.h"
#include "tessera/version.h"

namespace {

// The first Ctrl-C asks the running job to stop cleanly (it writes nothing); a second one ends the
// process at once, for work that does not check in often.
void OnInterrupt(int) {
  if (tessera::cli::g_interrupted.exchange(true)) std::_Exit(130);
}

int PrintError(const std::string& where, const std::string& what, int status) {
  std::cerr << "tessera: error: " << tessera::ErrorLine(where, what) << "\n";
  return status;
}

// CLI11 says "The following argument was not expected: x" plus a second line pointing at --help;
// keep its first sentence only, on our one-line form.
int PrintParseError(const CLI::ParseError& e) {
  std::string what = e.what();
  if (const auto nl = what.find('\n'); nl != std::string::npos) what.resize(nl);
  return PrintError("", what + " (see 'tessera help')", 2);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace tessera;
  // Frame-sized buffers (a few MB each) are allocated and freed per frame. glibc would map and
  // unmap each one, and touching fresh pages cost a fifth of a synthetic frame's time.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  std::signal(SIGINT, OnInterrupt);
  cli::Context context;
  CLI::App app("Tessera: RGB-D recordings of people to labelled datasets and attribute classifiers",
               "tessera");
  app.set_version_flag(
      "--version", std::string("tessera ") + TESSERA_VERSION + " (commit " TESSERA_GIT_COMMIT ")");
  app.require_subcommand(0, 1);
  app.footer("Run 'tessera help' for every command with an example.");
  cli::RegisterInit(app, context);
  cli::RegisterImport(app, context);
  cli::RegisterInfo(app, context);
  cli::RegisterFrames(app, context);
  cli::RegisterRenderFrame(app, context);
  cli::RegisterRelink(app, context);
  cli::RegisterWriteFixtures(app, context);
  cli::RegisterSynth(app, context);
  cli::RegisterAttributes(app, context);
  cli::RegisterPersons(app, context);
  cli::RegisterTrackCommands(app, context);
  cli::RegisterVote(app, context);
  cli::RegisterVotes(app, context);
  cli::RegisterLabels(app, context);
  cli::RegisterExport(app, context);
  cli::RegisterDataset(app, context);
  cli::RegisterFeatures(app, context);
  cli::RegisterFeaturesCache(app, context);
  cli::RegisterTessellations(app, context);
  cli::RegisterTrain(app, context);
  cli::RegisterEvaluate(app, context);
  cli::RegisterMergeCommands(app, context);
  cli::RegisterReport(app, context);
  cli::RegisterDetection(app, context);
  cli::RegisterHelp(app, context);
  try {
    app.parse(argc, argv);
    if (app.get_subcommands().empty()) std::cout << app.help();
    return 0;
  } catch (const CLI::Success& e) {  // --help, --version: CLI11 prints them
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return PrintParseError(e);
  } catch (const InputError& e) {
    return PrintError(e.where(), e.what(), 2);
  } catch (const std::filesystem::filesystem_error& e) {
    // An unreadable or vanished folder is the user's input, not our failure.
    return PrintError(e.path1().string(), e.code().message(), 2);
  } catch (const Cancelled&) {
    std::cerr << "tessera: cancelled; nothing was written\n";
    return 130;
  } catch (const std::exception& e) {
    return PrintError("internal error", e.what(), 1);
  }
}
