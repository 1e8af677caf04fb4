// `granum plugins`: what is installed, and each plugin's parameters from its schema (the same schema that
// validates scenarios), as terminal text or as the Markdown reference manual.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

#include <cstdlib>
#include <fstream>

#include "arguments.hpp"
#include "cli_common.hpp"
#include "error_contract.hpp"
#include "granum/campaign/study_file.hpp"
#include "granum/core/atomic_file.hpp"
#include "granum/geometry/seed_catalogue.hpp"
#include "granum/scenario/core_reference.hpp"
#include "granum/uncertainty/joint.hpp"
#include "granum/trace/simulation_trace.hpp"
#include "granum/trace/trace_spec.hpp"

namespace granum::cli {

namespace {

constexpr const char* kPluginsUsage =
    "usage: granum plugins [KIND] | plugins show KIND NAME | plugins show TABLE | plugins --markdown [FILE]\n"
    "  TABLE: a table of the core (simulation, checkpoint, checks, start, plugins, materials) or an input\n"
    "         file other than a scenario (study-file, trace-file, sim-trace-file, joint-file,\n"
    "         seed-catalogue)\n";

std::string unit_of(const ParamSpec& s) { return (s.unit.empty() || s.unit == "-") ? "" : s.unit; }

void print_params(const ParamSchema& schema, const std::string& indent, std::string& out) {
  for (const auto& s : schema) {
    out += fmt::format("{}{:<22} {:<18} {:<10} default {:<14} {}{}\n", indent, s.name, to_string(s.type), unit_of(s),
                       s.default_str(), s.doc, s.range_str().empty() ? "" : "  [" + s.range_str() + "]");
    if (!s.fields.empty()) print_params(s.fields, indent + "  ", out);
  }
}

void markdown_params(const ParamSchema& schema, const std::string& prefix, std::string& out) {
  for (const auto& s : schema) {
    std::string range = s.range_str();
    out += fmt::format("| `{}{}` | {} | {} | {} | {} | {} |\n", prefix, s.name, to_string(s.type), unit_of(s),
                       s.default_str(), range, s.doc);
    if (!s.fields.empty()) markdown_params(s.fields, prefix + s.name + ".", out);
  }
}

// The input files other than scenarios, with the schemas that validate them.
std::vector<CoreSection> input_files() {
  return {{"study-file", "A calibration study, `granum study run STUDY.toml`: the base scenario, the design, the "
                         "factors (dotted scenario keys), the responses, the goals.",
           campaign::study_file_schema()},
          {"trace-file", "A surrogate-level trace, `granum trace TRACE.toml`: the measured data, the declared model, "
                         "the candidate effects and the outputs (docs/trace.md).",
           trace::trace_file_schema()},
          {"joint-file", "A joint calibration over several measured conditions, `granum study joint JOINT.toml` "
                         "(docs/uncertainty.md).",
           uncertainty::joint_file_schema()},
          {"joint-file parameters.NAME", "One calibrated parameter of a joint-file.", uncertainty::joint_parameter_schema()},
          {"joint-file conditions.NAME", "One measured condition of a joint-file; a [sequential.NAME] step has the "
                                         "same fields and `point`.",
           uncertainty::joint_condition_schema(false)},
          {"sim-trace-file", "A simulation-backed trace, `granum trace TRACE.toml` with [model] scenario = ...: the "
                             "scenario, the declared parameters, the data and its conditions, the candidate effects "
                             "(docs/trace.md).",
           trace::sim_trace_file_schema()},
          {"seed-catalogue", "The size classes of a seed variety, share/seeds/NAME.toml, named by a "
                             "multisphere_axial shape's `catalogue`.",
           seed_catalogue_schema()}};
}

const std::string kTableHead = "| key | type | unit | default | allowed | description |\n|---|---|---|---|---|---|\n";

// What a contact model asks of the materials and of each material pair, for its section of the manual.
std::string markdown_contact_parameters(const Registry& reg, const std::string& name) {
  const ContactParameters cp = contact_parameters(reg, name);
  if (!cp.error.empty()) return fmt::format("Pair parameters: not listed ({}).\n\n", cp.error);
  std::string out;
  if (!cp.pair_params.empty()) {
    out += "Pair parameters, in `[interactions.\"a-b\"]` (every key one of its settings reads):\n\n" + kTableHead;
    markdown_params(cp.pair_params, "", out);
    out += "\n";
  }
  if (!cp.material_params.empty()) {
    out += "Material parameters it adds to `[materials.NAME]`:\n\n" + kTableHead;
    markdown_params(cp.material_params, "", out);
    out += "\n";
  }
  if (const RegistryEntry* e = reg.find(Kind::contact_model, name); e && !e->law.requires_models.empty())
    out += fmt::format("In a composite contact it needs `{}` in the other slots.\n\n",
                       fmt::join(e->law.requires_models, "`, `"));
  if (const RegistryEntry* e = reg.find(Kind::contact_model, name); e && !e->law.history.empty())
    out += fmt::format("Per-contact history, in order: `{}`.\n\n", fmt::join(e->law.history, "`, `"));
  return out;
}

std::string markdown(const Registry& reg) {
  std::string out =
      "# Granum reference\n\nGenerated by `granum plugins --markdown` from the parameter schemas that also "
      "validate scenarios. Do not edit by hand.\n\n## Scenario tables of the core\n\n";
  for (const CoreSection& c : core_sections()) {
    out += fmt::format("### `[{}]`\n\n{}\n\n", c.table, c.doc) + kTableHead;
    markdown_params(c.params, "", out);
    out += "\n";
  }
  for (Kind k : all_kinds()) {
    auto names = reg.names(k);
    if (names.empty()) continue;
    out += fmt::format("## {} plugins\n\n", to_string(k));
    for (const auto& n : names) {
      const auto* e = reg.find(k, n);
      out += fmt::format("### `{}` {}\n\n{}\n\n", n, k == Kind::contact_model ? fmt::format("(slot: {})", to_string(e->slot)) : "",
                         e->doc);
      out += fmt::format("Library: `{}`\n\n", std::filesystem::path(e->origin).filename().string());
      if (e->params.empty()) {
        out += "No parameters.\n\n";
        if (k == Kind::contact_model) out += markdown_contact_parameters(reg, n);
        continue;
      }
      out += kTableHead;
      markdown_params(e->params, "", out);
      out += "\n";
      if (k == Kind::contact_model) out += markdown_contact_parameters(reg, n);
    }
  }
  out += "## Other input files\n\n";
  for (const CoreSection& c : input_files()) {
    out += fmt::format("### {}\n\n{}\n\n", c.table, c.doc) + kTableHead;
    markdown_params(c.params, "", out);
    out += "\n";
  }
  return out;
}

// The kind as the user typed it ("walls" and "contacts" mean "wall" and "contact"), or an error with the known kinds.
// The kind as the registry names it ("walls" is "wall"); an unknown kind is refused with the closest one.
void resolve_kind(std::string& kind) {
  std::vector<std::string> kinds;
  for (Kind k : all_kinds()) kinds.push_back(to_string(k));
  if (std::find(kinds.begin(), kinds.end(), kind) != kinds.end()) return;
  if (kind.size() > 1 && kind.back() == 's' &&
      std::find(kinds.begin(), kinds.end(), kind.substr(0, kind.size() - 1)) != kinds.end()) {
    kind.pop_back();
    return;
  }
  const std::string m = closest_match(kind, kinds);
  throw std::invalid_argument(fmt::format("unknown plugin kind '{}'{}; the kinds are {}", kind,
                                          m.empty() ? "" : " (did you mean '" + m + "'?)", fmt::join(kinds, ", ")));
}

int plugins(const std::vector<std::string>& args) {
  OptionSpec spec;
  spec.flags = {"markdown", "help"};
  spec.short_names = {{"-h", "help"}};
  spec.max_positionals = 3;  // show KIND NAME
  const Arguments a = Arguments::parse(args, spec, "plugins");
  {
    const auto& p = a.positionals();
    const bool show = !p.empty() && p.front() == "show";
    if ((a.has("markdown") && p.size() > 1) || (!show && p.size() > 1))
      throw ArgumentError(fmt::format("unexpected argument '{}'", p.back()));
  }
  if (a.has("help")) {
    fmt::print("{}", kPluginsUsage);
    return kOk;
  }
  const std::vector<std::string>& pos = a.positionals();
  auto rt = make_runtime();
  std::vector<std::string> errors;
  rt->loader().load_all(&errors);
  const Registry& reg = rt->registry();
  if (a.has("markdown")) {  // --markdown [FILE]
    const std::string text = markdown(reg);
    if (pos.empty()) {
      fmt::print("{}", text);
    } else {
      write_file_atomically(pos.front(), text);
    }
    return errors.empty() ? kOk : kBadInput;
  }
  if (!pos.empty() && pos.front() == "show") {
    if (pos.size() == 2) {  // a core table: granum plugins show simulation
      const std::string table = pos[1];
      std::vector<std::string> tables;
      std::vector<CoreSection> sections = core_sections();
      for (CoreSection& f : input_files()) sections.push_back(std::move(f));
      for (const CoreSection& c : sections) {
        tables.push_back(c.table);
        if (c.table != table && c.table != table + ".NAME") continue;
        std::string out = fmt::format("[{}]\n  {}\n\nparameters:\n", c.table, c.doc);
        print_params(c.params, "  ", out);
        fmt::print("{}", out);
        return kOk;
      }
      const std::string m = closest_match(table, tables);
      throw std::invalid_argument(fmt::format("no core table or input file '{}'{}; they are {} (or give KIND NAME for a "
                                              "plugin)", table, m.empty() ? "" : " (did you mean '" + m + "'?)",
                                              fmt::join(tables, ", ")));
    }
    if (pos.size() < 3) throw ArgumentError("show needs KIND NAME or a TABLE (simulation, checks, ...)");
    std::string kind = pos[1];
    const std::string name = pos[2];
    resolve_kind(kind);
    for (Kind k : all_kinds()) {
      if (kind != to_string(k)) continue;
      const auto* e = reg.find(k, name);
      if (!e) {
        auto names = reg.names(k);
        auto m = closest_match(name, names);
        throw std::invalid_argument(fmt::format("no {} plugin named '{}'{}\n  known: {}", kind, name,
                                                m.empty() ? "" : " (did you mean '" + m + "'?)", fmt::join(names, ", ")));
      }
      std::string out = fmt::format("{} {}{}\n  {}\n  library: {}\n\nparameters:\n", kind, name,
                                    k == Kind::contact_model ? fmt::format(" (slot {})", to_string(e->slot)) : "",
                                    e->doc, e->origin);
      print_params(e->params, "  ", out);
      if (k == Kind::contact_model) {
        const ContactParameters cp = contact_parameters(reg, name);
        if (!cp.error.empty()) out += "\npair parameters: not listed (" + cp.error + ")\n";
        if (!cp.pair_params.empty()) {
          out += "\npair parameters, [interactions.\"a-b\"] (every key one of its settings reads):\n";
          print_params(cp.pair_params, "  ", out);
        }
        if (!cp.material_params.empty()) {
          out += "\nmaterial parameters it adds to [materials.NAME]:\n";
          print_params(cp.material_params, "  ", out);
        }
        if (!e->law.requires_models.empty())
          out += fmt::format("\nin a composite contact it needs: {}\n", fmt::join(e->law.requires_models, ", "));
        if (!e->law.history.empty())
          out += fmt::format("\nper-contact history, in order: {}\n", fmt::join(e->law.history, ", "));
      }
      fmt::print("{}", out);
      return kOk;
    }
    throw std::invalid_argument(fmt::format("unknown plugin kind '{}'", kind));  // resolve_kind lets none through
  }
  std::string only = pos.empty() ? "" : pos.front();
  if (!only.empty()) resolve_kind(only);
  for (Kind k : all_kinds()) {
    if (!only.empty() && only != to_string(k)) continue;
    auto names = reg.names(k);
    fmt::print("{} ({}):\n", to_string(k), names.size());
    for (const auto& n : names) {
      const auto* e = reg.find(k, n);
      fmt::print("  {:<28} {}\n", n, e->doc);
    }
  }
  fmt::print("\nsearched: {}\n", [&] {
    std::string d;
    for (const auto& p : rt->loader().search_dirs()) d += (d.empty() ? "" : ":") + p.string();
    return d;
  }());
  const char* isa_env = std::getenv("GRANUM_ISA");
  fmt::print("builds loaded: {} where a plugin has ISA variants (GRANUM_ISA={}; baseline, avx2 or auto)\n",
             to_string(rt->loader().isa()), isa_env && *isa_env ? isa_env : "auto");
  for (const auto& e : errors) fmt::print(stderr, "warning: {}\n", e);
  return kOk;
}

}  // namespace

int cmd_plugins(const std::vector<std::string>& args) {
  return under_contract({"plugins", kPluginsUsage, kBadInput}, [&args] { return plugins(args); });
}

}  // namespace granum::cli
