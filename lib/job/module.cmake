deform_module(job DEPS deform_core nlohmann_json::nlohmann_json)
