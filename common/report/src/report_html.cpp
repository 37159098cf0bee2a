#include <filesystem>

#include "formation/model/metrics.h"
#include "formation/report/report.h"
#include "report_assets.h"

namespace formation::report {

namespace {

void replace(std::string& text, const std::string& mark, const std::string& with) {
  const size_t at = text.find(mark);
  if (at == std::string::npos) throw std::logic_error("report.html template lacks " + mark);
  text.replace(at, mark.size(), with);
}

// JSON inside <script>: "</" would end the element early, so it is written
// as "<\/" (the same string to a JSON parser).
std::string script_safe(std::string text) {
  for (size_t at = 0; (at = text.find("</", at)) != std::string::npos; at += 3) text.replace(at, 2, "<\\/");
  return text;
}

std::string html_escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

std::string report_html(const nlohmann::json& data) {
  std::string page = assets::kReportHtml;
  replace(page, "@TITLE@", html_escaped("Mission report: " + data.value("scenario", std::string("?"))));
  replace(page, "/*@UPLOT_CSS@*/", assets::kUplotCss);
  replace(page, "/*@REPORT_CSS@*/", assets::kReportCss);
  // The data last: its text may contain the other marks.
  replace(page, "//@UPLOT_JS@", assets::kUplotJs);
  replace(page, "//@MAP_JS@", assets::kMapJs);
  replace(page, "//@SCENE3D_JS@", assets::kScene3dJs);
  replace(page, "//@REPORT_JS@", assets::kReportJs);
  replace(page, "/*@DATA@*/", script_safe(data.dump()));
  return page;
}

std::string write_report(const std::string& out_dir) {
  const RunRecord run = read_run(out_dir);
  const std::string path = (std::filesystem::path(out_dir) / "report.html").string();
  model::write_text_atomically(path, report_html(report_data(run)));
  return path;
}

void write_report_data(const std::string& out_dir, const std::string& path) {
  const RunRecord run = read_run(out_dir);
  model::write_text_atomically(path, report_data(run).dump() + "\n");
}

}  // namespace formation::report
