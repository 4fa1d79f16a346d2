#include "flatflight/io/benchmark_suite.h"

#include "embedded_files.h"
#include "yaml_reader.h"

namespace flatflight::io {
namespace {

// A list of key=value overrides at `key` of section s (absent: none).
std::vector<std::string> overrides_at(Section& s, const std::string& key) {
  std::vector<std::string> out;
  if (!s.has(key)) return out;
  const YAML::Node list = s.raw(key);
  if (!list.IsSequence()) fail(s.key(key), scalar_text(list), "must be a list of key=value");
  for (const auto& o : list) out.push_back(scalar_text(o));
  return out;
}

// The entries of the list at `key`, each read by f(Section&) and then finished.
template <class F>
void each_entry(Section& s, const std::string& key, F&& f) {
  const YAML::Node list = s.raw(key);
  if (!list.IsSequence() || list.size() == 0)
    fail(s.key(key), scalar_text(list), "must be a non-empty list");
  for (std::size_t i = 0; i < list.size(); ++i) {
    Section e(list[i], s.key(key) + "[" + std::to_string(i) + "]");
    f(e);
    e.finish();
  }
}

struct Scenario {
  std::string name;
  std::vector<std::string> set;
  std::vector<std::pair<std::string, std::vector<std::string>>> set_for;  ///< controller type
};
struct Controller {
  std::string label, type, output;
  std::vector<std::string> set;
};

std::vector<SuiteFlight> read_suite(const EmbeddedFile& file) {
  const YAML::Node root = YAML::Load(file.text);
  Section s(root, std::string("suite ") + file.name);
  const std::vector<std::string> vehicle = overrides_at(s, "vehicle");
  std::vector<std::pair<std::string, std::vector<std::string>>> paths;
  each_entry(s, "paths", [&](Section& e) {
    std::string name;
    e.text("name", name);
    paths.emplace_back(name, overrides_at(e, "set"));
  });
  std::vector<Scenario> scenarios;
  each_entry(s, "scenarios", [&](Section& e) {
    Scenario sc;
    e.text("name", sc.name);
    sc.set = overrides_at(e, "set");
    Section per = e.sub("set_for");
    if (e.has("set_for"))
      for (const auto& kv : e.raw("set_for"))
        sc.set_for.emplace_back(kv.first.Scalar(), overrides_at(per, kv.first.Scalar()));
    per.finish();
    scenarios.push_back(sc);
  });
  std::vector<Controller> controllers;
  each_entry(s, "controllers", [&](Section& e) {
    Controller c;
    e.text("label", c.label);
    e.text("type", c.type);
    e.text("output", c.output);
    c.set = overrides_at(e, "set");
    controllers.push_back(c);
  });
  s.finish();
  std::vector<SuiteFlight> flights;
  for (const auto& [path, path_overrides] : paths) {
    for (const Scenario& sc : scenarios) {
      for (const Controller& c : controllers) {
        SuiteFlight f{path, sc.name, c.label, vehicle};
        f.overrides.insert(f.overrides.end(), path_overrides.begin(), path_overrides.end());
        f.overrides.push_back("scenario=" + sc.name);
        f.overrides.push_back("controller.type=" + c.type);
        f.overrides.push_back("controller.output=" + c.output);
        f.overrides.insert(f.overrides.end(), c.set.begin(), c.set.end());
        f.overrides.insert(f.overrides.end(), sc.set.begin(), sc.set.end());
        for (const auto& [type, extra] : sc.set_for)
          if (type == c.type) f.overrides.insert(f.overrides.end(), extra.begin(), extra.end());
        flights.push_back(std::move(f));
      }
    }
  }
  return flights;
}

}  // namespace

std::vector<SuiteFlight> benchmark_suite(const std::string& name) {
  std::string names;
  for (const EmbeddedFile& f : suite_files()) {
    if (name == f.name) return read_suite(f);
    names += (names.empty() ? "" : ", ") + std::string(f.name);
  }
  throw ConfigError("--suite = '" + name + "' is not allowed: use " + names);
}

}  // namespace flatflight::io
