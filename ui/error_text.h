#pragma once

#include <QString>
#include <exception>

namespace tessera::ui {

// The CLI's one line for a refused input (ErrorLine: "<where>: <what>"), else the exception's
// text: what the Studio shows where the CLI would print its error (docs/studio.md).
QString ErrorLineOf(const std::exception& e);

}  // namespace tessera::ui
