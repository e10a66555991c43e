// tessera-studio [PROJECT] [--annotator NAME] (docs/studio.md).
#include <QApplication>
#include <QCommandLineParser>
#include <cstdio>
#include <memory>
#include <string_view>

#include "tessera/version.h"
#include "ui/main_window.h"

namespace {

bool AsksForHelpOrVersion(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "-h" || a == "--help" || a == "--help-all" || a == "-v" || a == "--version")
      return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  // --help and --version answer without a display, as on a cluster's login node.
  std::unique_ptr<QCoreApplication> app = AsksForHelpOrVersion(argc, argv)
                                              ? std::make_unique<QCoreApplication>(argc, argv)
                                              : std::make_unique<QApplication>(argc, argv);
  QCoreApplication::setOrganizationName("Tessera");
  QCoreApplication::setApplicationName("Tessera Studio");
  QCoreApplication::setApplicationVersion(TESSERA_VERSION);
  QCommandLineParser parser;
  parser.setApplicationDescription("Tessera Studio: annotate, review and browse Tessera projects");
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addPositionalArgument("PROJECT", "the project file to open (e.g. lab.db)", "[PROJECT]");
  const QCommandLineOption annotator("annotator", "the annotator whose votes you cast", "NAME");
  parser.addOption(annotator);
  const QCommandLineOption view(
      "view", "the view to open the project in: summary, annotate, recordings, review or results",
      "VIEW");
  parser.addOption(view);
  parser.process(*app);
  const QStringList views{"summary", "annotate", "recordings", "review", "results"};
  if (parser.isSet(view) && !views.contains(parser.value(view))) {
    std::fprintf(stderr, "--view: '%s' is not summary, annotate, recordings, review or results\n",
                 qPrintable(parser.value(view)));
    return 1;
  }
  tessera::ui::MainWindow window(parser.value(annotator));
  if (!parser.positionalArguments().isEmpty() &&
      window.OpenProject(parser.positionalArguments().front())) {
    if (parser.value(view) == "summary") window.ShowSummary();
    if (parser.value(view) == "annotate") window.ShowAnnotate();
    if (parser.value(view) == "recordings") window.ShowBrowser();
    if (parser.value(view) == "review") window.ShowReview();
    if (parser.value(view) == "results") window.ShowResults();
  }
  window.show();
  return QCoreApplication::exec();
}
