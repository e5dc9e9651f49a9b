// Scene files: TOML -> the validated structs of core/scene.hpp.
//
// Every problem is a pancake::InputError whose message reads `SOURCE:LINE: KEY: what is wrong`
// (or `--set KEY: what is wrong` for a command-line override), with the nearest valid key
// suggested for a typo. Nothing is simulated from a scene that did not pass.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/scene.hpp"

namespace pancake {

// reads and validates a scene file. overrides are `KEY=VALUE` strings (the command line's
// --set): VALUE is read as a TOML value, or as a string when it is not one, and an override
// that names an absent table creates it (`waves.height=4` switches waves on).
Scene load_scene(const std::filesystem::path& path, const std::vector<std::string>& overrides = {});

// the same from text already in memory; source_name stands for the file in messages and in
// Scene::path, and sha256 is taken of toml_text
Scene parse_scene_text(const std::string& toml_text, const std::string& source_name,
                       const std::vector<std::string>& overrides = {});

// every key a scene may set, as "table.key"; keys of repeated tables read
// "floes.place[].position" and "render.cameras.<name>.fov"
std::vector<std::string> valid_scene_keys();

}  // namespace pancake
