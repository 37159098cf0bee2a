#pragma once
// The dashboard's web assets, compiled in (common/cmake/EmbedAssets.cmake).
namespace formation::ground_station::assets {
extern const char kDashboardHtml[], kDashboardCss[], kDashboardJs[], kMapJs[];
}
