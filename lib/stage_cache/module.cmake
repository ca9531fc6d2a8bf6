# lib/stage_cache: the stage model (precompute -> anchors -> solve), the content-addressed cache of
# stage results with their revisions, and the manifest of finished frame outputs.
deform_module(stage_cache DEPS deform_core nlohmann_json::nlohmann_json)
