#include "ui/error_text.h"

#include "core/util/error.h"

namespace tessera::ui {

QString ErrorLineOf(const std::exception& e) {
  if (const auto* input = dynamic_cast<const InputError*>(&e))
    return QString::fromStdString(ErrorLine(input->where(), input->what()));
  return QString::fromUtf8(e.what());
}

}  // namespace tessera::ui
