#pragma once
// The web assets compiled into the report library (common/cmake/EmbedAssets.cmake).
namespace formation::report::assets {
extern const char kReportHtml[], kReportCss[], kReportJs[], kMapJs[], kUplotJs[], kUplotCss[], kScene3dJs[];
}
