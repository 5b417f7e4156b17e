#pragma once
// Private helper: the items of a config list as ConfigNodes that keep the file and key path ("a.b[2]").
#include <humanpt/config.hpp>

#include <string>
#include <vector>

namespace humanpt::detail {

inline ConfigNode list_item(const ConfigNode& list, std::size_t i) {
  return ConfigNode(list.yaml()[i], list.file(), list.path() + "[" + std::to_string(i) + "]");
}

/// A list's items; a single scalar counts as a list of one. @throws ConfigError for a map.
inline std::vector<ConfigNode> list_items(const ConfigNode& node, const std::string& expected) {
  if (node.yaml().IsScalar()) return {node};
  if (!node.yaml().IsSequence()) node.fail("expected " + expected);
  std::vector<ConfigNode> items;
  for (std::size_t i = 0; i < node.yaml().size(); ++i) items.push_back(list_item(node, i));
  return items;
}

}  // namespace humanpt::detail
