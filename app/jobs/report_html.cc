// report.html: one self-contained page (styles inline, images by relative path) from report.json,
// so that the page and the JSON cannot disagree.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "app/jobs/report_parts.h"

namespace tessera::report {
namespace {

constexpr const char* kStyle = R"css(
body { font-family: sans-serif; margin: 2em auto; max-width: 1200px; color: #222; }
h1 { font-size: 1.6em; } h2 { margin-top: 2em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: 0.8em 0; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: right; }
th:first-child, td:first-child { text-align: left; }
th { background: #f2f2f2; }
td.missing { color: #999; font-style: italic; }
td.best { font-weight: bold; }
.warning { background: #fde2e2; border: 2px solid #c0392b; color: #7b1d13; padding: 0.8em 1em;
           font-size: 1.1em; font-weight: bold; margin: 1em 0; }
.note { background: #fff6d6; border: 1px solid #d4b106; padding: 0.6em 1em; margin: 1em 0; }
.charts img { max-width: 100%; border: 1px solid #ddd; margin: 0.4em 0; }
.sheet { display: flex; flex-wrap: wrap; gap: 6px; }
.sheet figure { margin: 0; border: 1px solid #ddd; }
.sheet figcaption { font-size: 0.8em; padding: 0.2em 0.4em; max-width: 280px; }
.wrong { color: #c0392b; font-weight: bold; }
.small { color: #666; font-size: 0.9em; }
)css";

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string Text(const json& value) {
  if (value.is_string()) return Escape(value.get<std::string>());
  if (value.is_null()) return "";
  return Escape(value.dump());
}

std::string Td(const std::string& html, const std::string& cls = "") {
  return cls.empty() ? "<td>" + html + "</td>" : "<td class=\"" + cls + "\">" + html + "</td>";
}

double MeanOf(const json& cell) { return cell.is_object() ? cell["mean"].get<double>() : -1.0; }

// The paper sets the best of a Fig. 3 row and of a Fig. 4 column in bold.
std::vector<bool> BestInRow(const json& row) {
  if (row["attribute"] == kControlAttribute) return std::vector<bool>(row["cells"].size(), false);
  double top = -1.0;
  for (const json& cell : row["cells"]) top = std::max(top, MeanOf(cell));
  std::vector<bool> best;
  for (const json& cell : row["cells"]) best.push_back(cell.is_object() && MeanOf(cell) == top);
  return best;
}

std::vector<bool> BestInColumn(const json& rows, size_t row) {
  std::vector<bool> best;
  for (size_t c = 0; c < rows[row]["cells"].size(); ++c) {
    double top = -1.0;
    for (const json& r : rows) top = std::max(top, MeanOf(r["cells"][c]));
    const json& cell = rows[row]["cells"][c];
    best.push_back(cell.is_object() && MeanOf(cell) == top);
  }
  return best;
}

// Each cell with the paper's figure for it beneath, where the paper prints one; with `pooled`
// also the accuracy of all rounds' test frames together, which is how Fig. 4's figures are
// taken (docs/evaluation.md, Subsets).
std::string CellsHtml(const json& row, const std::vector<bool>& best, bool pooled = false) {
  std::string html;
  for (size_t i = 0; i < row["cells"].size(); ++i) {
    const json& cell = row["cells"][i];
    const json& paper = row["paper"][i];
    const std::string beside = paper.is_number() ? "<br><span class=\"small\">paper " +
                                                       Percent(paper.get<double>()) + "</span>"
                                                 : "";
    if (cell.is_object()) {
      const std::string pooled_text = pooled && cell.value("pooled", json()).is_number()
                                          ? "<br><span class=\"small\">pooled " +
                                                Percent(cell["pooled"].get<double>()) + "</span>"
                                          : "";
      html += Td(MeanStdText(cell) + pooled_text + beside, best[i] ? "best" : "");
    } else {
      html += Td(Text(row["missing"][i]) + beside, "missing");
    }
  }
  return html;
}

std::string Charts(const json& report, const std::string& section) {
  std::string html = "<div class=\"charts\">\n";
  for (const json& c : report["charts"]) {
    if (c["section"] != section) continue;
    html += "<figure><img src=\"" + Text(c["file"]) + "\" alt=\"" + Text(c["caption"]) +
            "\"><figcaption class=\"small\">" + Text(c["caption"]) + "</figcaption></figure>\n";
  }
  return html + "</div>\n";
}

std::string Header(const json& report) {
  const json& x = report["experiment"];
  std::string html = "<h1>Evaluation report: " + Text(x["name"]) + "</h1>\n<table>\n";
  for (const char* key :
       {"id", "kind", "created_at", "dataset_file", "grid", "rounds", "weak", "backend", "boost",
        "seed", "frame_step", "samples", "persons", "subjects"}) {
    html += "<tr><th>" + std::string(key) + "</th>" + Td(Text(x[key])) + "</tr>\n";
  }
  html += "</table>\n";
  for (const json& w : report["warnings"]) html += "<div class=\"warning\">" + Text(w) + "</div>\n";
  if (!report["dataset"]["available"].get<bool>()) {
    html += "<div class=\"note\">" + Text(report["dataset"]["note"]) + "</div>\n";
  }
  html += "<h2>Checks</h2>\n<ul>\n";
  for (const json& s : report["statements"]) html += "<li>" + Text(s) + "</li>\n";
  return html + "</ul>\n";
}

std::string Fig3(const json& report) {
  const json& fig3 = report["fig3"];
  std::string html =
      "<h2>Fig. 3: feature sets on sequence 1</h2>\n<p class=\"small\">Accuracy on balanced test "
      "sets, mean ± std over rounds; n<sub>pos</sub>, n<sub>neg</sub>: persons per label.</p>\n"
      "<table>\n<tr><th>attribute</th><th>n<sub>pos</sub></th><th>n<sub>neg</sub></th>";
  for (const json& c : fig3["columns"]) html += "<th>" + Text(c["label"]) + "</th>";
  html += "</tr>\n";
  for (const json& row : fig3["rows"]) {
    html += "<tr>" + Td(Text(row["attribute"])) + Td(Text(row["n_pos"])) + Td(Text(row["n_neg"])) +
            CellsHtml(row, BestInRow(row)) + "</tr>\n";
  }
  return html + "</table>\n" + Charts(report, "fig3");
}

std::string Fig4(const json& report) {
  const json& fig4 = report["fig4"];
  std::string html =
      "<h2>Fig. 4: the full dataset</h2>\n<p class=\"small\">One model per round, trained on "
      "sequences (1)-(4), scored on the frames of its balanced test set of sequence (1), of "
      "(1)-(3), of all, and of those farther than the far distance. Pooled: all rounds' frames "
      "together, as the paper's figures are taken. [1]: the geometric features of Table I; Ours: "
      "extents, Y'CbCr, scaling.</p>\n";
  for (const json& table : fig4["tables"]) {
    html += "<table>\n<tr><th>" + Text(table["attribute"]) + "</th>";
    for (const json& s : fig4["subsets"]) html += "<th>" + Text(s["name"]) + "</th>";
    html += "</tr>\n";
    const json& rows = table["rows"];
    for (size_t r = 0; r < rows.size(); ++r) {
      html += "<tr>" + Td(Text(rows[r]["method"])) +
              CellsHtml(rows[r], BestInColumn(rows, r), true) + "</tr>\n";
    }
    html += "</table>\n";
  }
  return html + Charts(report, "fig4");
}

std::string Fig5(const json& report) {
  std::string html =
      "<h2>Fig. 5: features used</h2>\n<p class=\"small\">The 10 features most used by the "
      "stumps of each attribute's main cell: stumps summed over rounds, per model, and per model "
      "over n<sub>weak</sub>.</p>\n";
  for (const json& entry : report["fig5"]) {
    if (entry["features"].empty()) continue;
    html += "<table>\n<tr><th>" + Text(entry["attribute"]) + " (" + Text(entry["cell"]) + ", " +
            Text(entry["models"]) +
            " models)</th><th>stumps</th><th>per model</th><th>share of n<sub>weak</sub></th>"
            "</tr>\n";
    for (const json& f : entry["features"]) {
      char per_model[32];
      std::snprintf(per_model, sizeof per_model, "%.1f", f["per_model"].get<double>());
      html += "<tr>" + Td(Text(f["name"])) + Td(Text(f["stumps"])) + Td(per_model) +
              Td(Percent(f["share"].get<double>())) + "</tr>\n";
    }
    html += "</table>\n";
  }
  return html + Charts(report, "fig5");
}

std::string Metrics(const json& report) {
  static const char* const kScores[] = {"accuracy",        "frame_ma",  "frame_f1",
                                        "person_accuracy", "person_ma", "person_f1",
                                        "train_accuracy"};
  std::string html =
      "<h2>Scores per frame and per person</h2>\n<p class=\"small\">accuracy: balanced test "
      "frames; mA: mean of the two recalls; F1 of the yes class; per person: the majority of a "
      "person's frames; train: the training side (a gap to the test side is overfitting).</p>\n"
      "<table>\n<tr><th>attribute</th><th>cell</th><th>models</th><th>test persons</th>"
      "<th>accuracy</th><th>frame mA</th><th>frame F1</th><th>person accuracy</th>"
      "<th>person mA</th><th>person F1</th><th>train accuracy</th></tr>\n";
  for (const json& row : report["metrics"]) {
    char persons[32];
    std::snprintf(persons, sizeof persons, "%.1f", row["test_persons"].get<double>());
    html += "<tr>" + Td(Text(row["attribute"])) + Td(Text(row["cell"])) + Td(Text(row["models"])) +
            Td(persons);
    for (const char* s : kScores) {
      html += row[s].is_object() ? Td(MeanStdText(row[s])) : Td("n/a", "missing");
    }
    html += "</tr>\n";
  }
  return html + "</table>\n";
}

std::string FailureCaption(const json& f) {
  std::string where = f["frame"].is_null() ? "frame unknown" : "frame " + Text(f["frame"]);
  if (f["distance"].is_number()) {
    char d[32];
    std::snprintf(d, sizeof d, ", %.1f m", f["distance"].get<double>());
    where += d;
  }
  char score[32];
  std::snprintf(score, sizeof score, "%+.2f", f["score"].get<double>());
  return "<span class=\"wrong\">predicted " + std::string(f["predicted"] == 1 ? "yes" : "no") +
         "</span> (label " + (f["label"] == 1 ? "yes" : "no") + "), score " + score + ", round " +
         Text(f["run"]) + "<br>" + Text(f["person"]) + ", " + where + ", sample " +
         Text(f["sample"]);
}

std::string Failures(const json& report) {
  const json& failures = report["failures"];
  std::string html =
      "<h2>Fig. 6: failure cases</h2>\n<p class=\"small\">The most confident mistakes (largest "
      "|score| among wrong test predictions) of each attribute's main cell, each sample once; "
      "RGB crop and depth crop (near is bright), captioned with the predicted, wrong "
      "label.</p>\n";
  for (const json& a : failures["attributes"]) {
    html += "<h3>" + Text(a["attribute"]) + ": " + std::to_string(a["cases"].size()) + " of " +
            Text(a["wrong_samples"]) + " wrongly predicted test samples, " + Text(a["cell"]) +
            "</h3>\n<div class=\"sheet\">\n";
    for (const json& f : a["cases"]) {
      html += "<figure>";
      if (f["image"].is_string()) html += "<img src=\"" + Text(f["image"]) + "\" alt=\"\">";
      html += "<figcaption>" + FailureCaption(f) + "</figcaption></figure>\n";
    }
    html += "</div>\n";
  }
  return html;
}

}  // namespace

std::string ReportHtml(const json& report) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
         Text(report["experiment"]["name"]) + " - Tessera report</title>\n<style>" + kStyle +
         "</style>\n</head>\n<body>\n" + Header(report) + Fig3(report) + Fig4(report) +
         Fig5(report) + Metrics(report) + "<h2>Accuracy against distance</h2>\n" +
         Charts(report, "distance") + Failures(report) + "</body>\n</html>\n";
}

}  // namespace tessera::report
