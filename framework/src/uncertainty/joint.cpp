// Joint calibration specification (TOML) and the sequential procedure it is compared with.
#include "granum/uncertainty/joint.hpp"

#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "granum/config/toml.hpp"
#include "granum/config/validate.hpp"
#include "granum/io/json_file.hpp"
#include "granum/uncertainty/posterior.hpp"
#include "granum/uncertainty/posterior_data.hpp"

namespace granum::uncertainty {

namespace fs = std::filesystem;

const ParamSchema& joint_file_schema() {
  static const ParamSchema s = {
      ParamSpec::string("data", "Measured CSV of every condition that does not name its own, relative to this file").opt(),
      ParamSpec::string("response", "Response column of that CSV").opt(),
      ParamSpec::table("parameters", "The calibrated parameters, one table each: A = { range = [0, 0.6] } "
                                     "(fields: joint-file parameters.NAME)", {})
          .any_fields(),
      ParamSpec::table("surrogates", "The response surfaces: NAME = \"fit.json\" (a `study fit --json` output)", {})
          .any_fields(),
      ParamSpec::table("conditions", "The measured conditions of the joint likelihood, one table each (fields: "
                                     "joint-file conditions.NAME)", {})
          .any_fields(),
      ParamSpec::table("sequential", "The steps of the sequential procedure it is compared with, in order, each a "
                                     "condition table with an optional point = { A = 0.15 }", {})
          .any_fields()
          .opt(),
      ParamSpec::string_list("axes", "The two parameters of the HDR picture").opt(),
  };
  return s;
}

const ParamSchema& joint_parameter_schema() {
  static const ParamSchema s = {
      ParamSpec::real_list("range", "", "[low, high]: the prior box"),
      ParamSpec::string("prior", "Prior inside the box").one_of({"uniform", "normal"}).def("uniform"),
      ParamSpec::real("mean", "", "Normal prior: mean").opt(),
      ParamSpec::real("sd", "", "Normal prior: standard deviation").positive().opt(),
  };
  return s;
}

const ParamSchema& joint_condition_schema(bool sequential) {
  static const ParamSchema base = {
      ParamSpec::string("surrogate", "Name of its surrogate in [surrogates]"),
      ParamSpec::table("where", "Rows of the CSV that belong to it: COLUMN = value", {}).any_fields().opt(),
      ParamSpec::table("map", "Surrogate factor = parameter name (default: the same name)", {}).any_fields().opt(),
      ParamSpec::table("fixed", "Surrogate factor = a fixed value", {}).any_fields().opt(),
      ParamSpec::string("data", "Its measured CSV (default: the top-level data)").opt(),
      ParamSpec::string("response", "Its response column (default: the top-level response)").opt(),
  };
  static const ParamSchema step = [] {
    ParamSchema s = base;
    s.push_back(ParamSpec::table("point", "The declared point of its new parameters (default: fitted)", {})
                    .any_fields()
                    .opt());
    return s;
  }();
  return sequential ? step : base;
}

namespace {

[[noreturn]] void fail(const std::string& file, const toml::source_region& r, const std::string& msg) {
  throw std::invalid_argument(fmt::format("{}:{}:{}: error: {}", file, r.begin.line, r.begin.column, msg));
}

std::string str(const std::string& file, const toml::table& t, const char* key, bool required, const std::string& dflt = "") {
  const toml::node* n = t.get(key);
  if (!n) {
    if (required) fail(file, t.source(), fmt::format("missing key '{}'", key));
    return dflt;
  }
  if (!n->is_string()) fail(file, n->source(), fmt::format("'{}' must be a string", key));
  return std::string(*n->as_string());
}

double num(const std::string& file, const toml::node& n, const std::string& what) {
  if (!n.is_number()) fail(file, n.source(), fmt::format("{} must be a number", what));
  return n.value<double>().value_or(0.0);
}

std::string scalar_text(const std::string& file, const toml::node& n) {
  if (n.is_string()) return std::string(*n.as_string());
  if (n.is_integer()) return fmt::format("{}", n.value<long long>().value_or(0));
  if (n.is_floating_point()) return fmt::format("{}", n.value<double>().value_or(0.0));
  fail(file, n.source(), "a condition value must be a string or a number");
}

struct Context {
  std::string file;
  fs::path dir;
  std::string data, response;
  std::map<std::string, std::shared_ptr<const Surrogate>> surrogates;
  std::string resolve(const std::string& p) const { return fs::path(p).is_absolute() ? p : (dir / p).string(); }
};

// A condition table (surrogate, where, map, fixed, data, response) -> likelihood term of the problem.
LikelihoodTerm condition(const Context& c, const CalibrationProblem& pb, const std::string& section,
                         const std::string& name, const toml::table& t) {
  Diagnostics diags;
  validate_table(t, joint_condition_schema(section == "sequential"), section + "." + name, diags, nullptr);
  diags.throw_if_any();
  const std::string sname = str(c.file, t, "surrogate", true);
  const auto it = c.surrogates.find(sname);
  if (it == c.surrogates.end()) fail(c.file, t.get("surrogate")->source(), fmt::format("no surrogate '{}' in [surrogates]", sname));
  std::vector<std::pair<std::string, std::string>> where, map;
  std::vector<std::pair<std::string, double>> fixed;
  if (const toml::table* w = t["where"].as_table())
    for (const auto& [k, v] : *w) where.emplace_back(std::string(k.str()), scalar_text(c.file, v));
  if (const toml::table* m = t["map"].as_table())
    for (const auto& [k, v] : *m) {
      if (!v.is_string()) fail(c.file, v.source(), "map values must be parameter names");
      map.emplace_back(std::string(k.str()), std::string(*v.as_string()));
    }
  if (const toml::table* f = t["fixed"].as_table())
    for (const auto& [k, v] : *f) fixed.emplace_back(std::string(k.str()), num(c.file, v, "a fixed value"));
  const std::string raw = str(c.file, t, "data", false, c.data);
  const std::string response = str(c.file, t, "response", false, c.response);
  if (raw.empty() || response.empty()) fail(c.file, t.source(), "no data file / response (set them at the top or in the condition)");
  const std::string data = c.resolve(raw);
  try {
    return pb.make_term(name, it->second, observation_from_csv(data, response, where), map, fixed);
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    if (msg.find(": error: ") != std::string::npos) throw;
    fail(c.file, t.source(), msg);
  }
}

}  // namespace

JointSpec read_joint_spec(const std::string& path) {
  const toml::table root = read_toml_file(path, "joint calibration file");
  {
    Diagnostics diags;
    validate_table(root, joint_file_schema(), "", diags, nullptr);
    diags.throw_if_any();
  }
  JointSpec s;
  s.path = path;
  Context c;
  c.file = path;
  c.dir = fs::path(path).parent_path();
  c.data = str(path, root, "data", false);
  c.response = str(path, root, "response", false);

  const toml::table* params = root["parameters"].as_table();
  if (!params || params->empty()) fail(path, root.source(), "missing table [parameters]");
  for (const auto& [k, v] : *params) {
    const toml::table* t = v.as_table();
    if (!t) fail(path, v.source(), "a parameter is a table: A = { range = [0, 0.6] }");
    Diagnostics diags;
    validate_table(*t, joint_parameter_schema(), "parameters." + std::string(k.str()), diags, nullptr);
    diags.throw_if_any();
    Parameter p;
    p.name = std::string(k.str());
    const toml::array* r = (*t)["range"].as_array();
    if (!r || r->size() != 2) fail(path, t->source(), fmt::format("parameter '{}' needs range = [low, high]", p.name));
    p.lower = num(path, *r->get(0), "range");
    p.upper = num(path, *r->get(1), "range");
    if (!(p.upper > p.lower)) fail(path, r->source(), "empty range");
    const std::string prior = str(path, *t, "prior", false, "uniform");
    if (prior == "normal") {
      p.prior = PriorKind::Normal;
      if (!t->get("mean") || !t->get("sd")) fail(path, t->source(), "a normal prior needs mean and sd");
      p.mean = num(path, *t->get("mean"), "mean");
      p.sd = num(path, *t->get("sd"), "sd");
      if (!(p.sd > 0)) fail(path, t->get("sd")->source(), "sd must be > 0");
    } else if (prior != "uniform") {
      fail(path, t->get("prior")->source(), "prior must be \"uniform\" or \"normal\"");
    }
    s.problem.parameters.push_back(p);
  }
  const toml::table* sur = root["surrogates"].as_table();
  if (!sur) fail(path, root.source(), "missing table [surrogates] (name = \"fit.json\")");
  for (const auto& [k, v] : *sur) {
    if (!v.is_string()) fail(path, v.source(), "a surrogate is the path of a fit JSON");
    const std::string file = c.resolve(std::string(*v.as_string()));
    auto sp = std::make_shared<Surrogate>();
    try {
      *sp = surrogate_from_json(io::read_json(file));
    } catch (const std::invalid_argument& e) {
      fail(path, v.source(), fmt::format("{}: {}", file, e.what()));
    }
    sp->name = std::string(k.str());
    c.surrogates[std::string(k.str())] = sp;
  }
  const toml::table* conds = root["conditions"].as_table();
  if (!conds || conds->empty()) fail(path, root.source(), "missing table [conditions]");
  for (const auto& [k, v] : *conds) {
    if (!v.is_table()) fail(path, v.source(), "a condition is a table");
    s.problem.terms.push_back(condition(c, s.problem, "conditions", std::string(k.str()), *v.as_table()));
  }
  if (const toml::table* seq = root["sequential"].as_table())
    for (const auto& [k, v] : *seq) {
      if (!v.is_table()) fail(path, v.source(), "a sequential step is a table");
      SequentialStep st;
      st.name = std::string(k.str());
      st.term = condition(c, s.problem, "sequential", st.name, *v.as_table());
      if (const toml::table* pt = (*v.as_table())["point"].as_table())
        for (const auto& [pk, pv] : *pt) {
          if (s.problem.index_of(std::string(pk.str())) < 0) fail(path, pv.source(), fmt::format("'{}' is not a parameter", pk.str()));
          st.point[std::string(pk.str())] = num(path, pv, "a point value");
        }
      s.sequential.push_back(st);
    }
  if (const toml::array* ax = root["axes"].as_array()) {
    for (const auto& e : *ax) {
      if (!e.is_string() || s.problem.index_of(std::string(*e.as_string())) < 0) fail(path, e.source(), "axes must name parameters");
      s.axes.emplace_back(*e.as_string());
    }
    if (s.axes.size() != 2) fail(path, ax->source(), "axes = [\"X\", \"Y\"]");
  }
  return s;
}

SequentialResult sequential_estimate(const JointSpec& spec) {
  const CalibrationProblem& pb = spec.problem;
  const int d = pb.dims();
  SequentialResult r;
  r.point = 0.5 * (pb.lower() + pb.upper());
  r.source.assign(static_cast<std::size_t>(d), "box centre (no step sets it)");
  std::vector<bool> set(static_cast<std::size_t>(d), false);
  for (const auto& st : spec.sequential) {
    std::vector<bool> free(static_cast<std::size_t>(d), false);
    bool any = false;
    for (int p : st.term.parameter)
      if (p >= 0 && !set[static_cast<std::size_t>(p)]) { free[static_cast<std::size_t>(p)] = true; any = true; }
    if (!any) continue;
    bool declared = true;
    for (int j = 0; j < d; ++j)
      if (free[static_cast<std::size_t>(j)] && !st.point.count(pb.parameters[static_cast<std::size_t>(j)].name)) declared = false;
    if (declared) {
      for (int j = 0; j < d; ++j)
        if (free[static_cast<std::size_t>(j)]) r.point(j) = st.point.at(pb.parameters[static_cast<std::size_t>(j)].name);
    } else {
      const LikelihoodTerm& t = st.term;
      r.point = maximize_in_box([&](const Eigen::VectorXd& x) { return t.log_likelihood(x); }, r.point, pb.lower(),
                                pb.upper(), free);
    }
    for (int j = 0; j < d; ++j)
      if (free[static_cast<std::size_t>(j)]) {
        set[static_cast<std::size_t>(j)] = true;
        r.source[static_cast<std::size_t>(j)] = fmt::format("{} ({})", st.name, declared ? "declared point" : "fitted");
      }
  }
  return r;
}

}  // namespace granum::uncertainty
