#include "granum/scenario/runtime.hpp"

namespace granum {

Runtime::Runtime(std::vector<std::filesystem::path> plugin_dirs) : loader_(registry_) {
  loader_.add_env_search_dirs();
  for (const auto& d : plugin_dirs) loader_.add_search_dir(d);
}

}  // namespace granum
