#pragma once
// The JSON schemas of @foxglove/schemas the bridge advertises, by schema
// name (one JSON object), compiled in at build time (CMakeLists.txt:
// web/foxglove-schemas.cjs, then common/cmake/EmbedAssets.cmake).

namespace formation::ground_station::assets {
extern const char kFoxgloveSchemas[];
}  // namespace formation::ground_station::assets
