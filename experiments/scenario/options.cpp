// Scenario options. Every name, type, unit, default and range comes from
// docs/options.md via the generated options_table.inc; this file only binds
// each row to its Scenario field and parses values. Values are registered as
// plain strings and parsed here, so the command line, the INI files and grid
// runners (setOption) share one parser and one set of error messages.
#include "experiments/scenario/options.h"

#include "experiments/scenario/ini.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <system_error>

#include <boost/program_options/cmdline.hpp>
#include <boost/program_options/parsers.hpp>

namespace po = boost::program_options;

namespace lwr {
namespace {

#include "options_table.inc"

// ---------------------------------------------------------------------------
// Bindings: option name -> Scenario field. The field's C++ type fixes the
// option type, so a row whose type disagrees with its field is caught by
// optionBindingErrors() (and its test) rather than at a user's run.

struct Binding {
  const char* name;
  OptionType type;
  int count;
  std::function<void(Scenario&, const AttributeValue&)> set;
  std::function<AttributeValue(const Scenario&)> get;
  std::size_t offset, size, align;  // of the field in Scenario, to find unbound fields
};

template <class T>
struct FieldTraits;

template <>
struct FieldTraits<double> {
  static constexpr OptionType type = OptionType::Double;
  static constexpr int count = 0;
  static void set(double& f, const AttributeValue& v) { f = std::get<double>(v); }
  static AttributeValue get(double f) { return f; }
};

template <>
struct FieldTraits<int> {
  static constexpr OptionType type = OptionType::Int;
  static constexpr int count = 0;
  static void set(int& f, const AttributeValue& v) { f = static_cast<int>(std::get<double>(v)); }
  static AttributeValue get(int f) { return static_cast<double>(f); }
};

template <>
struct FieldTraits<bool> {
  static constexpr OptionType type = OptionType::Bool;
  static constexpr int count = 0;
  static void set(bool& f, const AttributeValue& v) { f = std::get<double>(v) != 0.0; }
  static AttributeValue get(bool f) { return f ? 1.0 : 0.0; }
};

template <>
struct FieldTraits<std::string> {
  static constexpr OptionType type = OptionType::String;
  static constexpr int count = 0;
  static void set(std::string& f, const AttributeValue& v) { f = std::get<std::string>(v); }
  static AttributeValue get(const std::string& f) { return f; }
};

template <int N>
struct FieldTraits<Eigen::Matrix<double, N, 1>> {
  static constexpr OptionType type = OptionType::DoubleVector;
  static constexpr int count = N;
  static void set(Eigen::Matrix<double, N, 1>& f, const AttributeValue& v) {
    f = Eigen::Map<const Eigen::Matrix<double, N, 1>>(std::get<std::vector<double>>(v).data());
  }
  static AttributeValue get(const Eigen::Matrix<double, N, 1>& f) {
    return std::vector<double>(f.data(), f.data() + N);
  }
};

template <class T>
Binding bind(const char* name, T Scenario::*field) {
  using Traits = FieldTraits<T>;
  static const Scenario probe;
  const auto offset = static_cast<std::size_t>(reinterpret_cast<const char*>(&(probe.*field)) -
                                               reinterpret_cast<const char*>(&probe));
  return {name,
          Traits::type,
          Traits::count,
          [field](Scenario& s, const AttributeValue& v) { Traits::set(s.*field, v); },
          [field](const Scenario& s) { return Traits::get(s.*field); },
          offset,
          sizeof(T),
          alignof(T)};
}

// One line per option of docs/options.md (any order; the table's order rules).
const std::vector<Binding>& bindings() {
  static const std::vector<Binding> registry = {
      bind("name", &Scenario::name),
      bind("model.file", &Scenario::model_file),
      bind("model.rotor_inertia_scale", &Scenario::rotor_inertia_scale),
      bind("model.controller_file", &Scenario::controller_model_file),
      bind("model.controller_dynamics", &Scenario::controller_dynamics_set),
      bind("model.controller_mass_scale", &Scenario::controller_mass_scale),
      bind("plant.rotor_model", &Scenario::rotor_model),
      bind("trajectory.q_initial", &Scenario::q_initial_rad),
      bind("trajectory.direction", &Scenario::line_direction),
      bind("trajectory.start_offset", &Scenario::start_offset_m),
      bind("trajectory.length", &Scenario::line_length_m),
      bind("trajectory.duration", &Scenario::motion_time_s),
      bind("trajectory.rest_before", &Scenario::rest_before_s),
      bind("trajectory.rest_after", &Scenario::rest_after_s),
      bind("trajectory.ramp_fraction", &Scenario::ramp_fraction),
      bind("trajectory.cruise_fraction", &Scenario::cruise_fraction),
      bind("obstacle.enabled", &Scenario::obstacle_enabled),
      bind("obstacle.center", &Scenario::obstacle_center_m),
      bind("obstacle.radius", &Scenario::obstacle_radius_m),
      bind("obstacle.stiffness", &Scenario::obstacle_stiffness_N_per_mn),
      bind("obstacle.exponent", &Scenario::obstacle_exponent),
      bind("obstacle.damping", &Scenario::obstacle_damping_s_per_m),
      bind("control.rate", &Scenario::control_rate_Hz),
      bind("control.Kp", &Scenario::Kp_per_s2),
      bind("control.Kd", &Scenario::Kd_per_s),
      bind("control.K_V0", &Scenario::K_V0_Nms_per_rad),
      bind("control.saturation", &Scenario::saturation),
      bind("strategy", &Scenario::strategy),
      bind("observer.K_I", &Scenario::K_I_per_s),
      bind("observer.quadrature", &Scenario::observer_quadrature),
      bind("observer.filter", &Scenario::observer_filter),
      bind("monitor.r_low", &Scenario::r_low_Nm),
      bind("monitor.r_low_scale", &Scenario::r_low_scale),
      bind("monitor.r_relax", &Scenario::r_relax_Nm),
      bind("monitor.r_abort", &Scenario::r_abort_Nm),
      bind("monitor.relax_hysteresis", &Scenario::relax_hysteresis_Nm),
      bind("strategy.K_R0", &Scenario::K_R0),
      bind("strategy.K_R", &Scenario::K_R),
      bind("strategy.K_V", &Scenario::K_V_Nms_per_rad),
      bind("strategy.K_V_reflex", &Scenario::K_V_reflex_Nms_per_rad),
      bind("strategy.null_projector", &Scenario::null_projector),
      bind("strategy.excitation", &Scenario::excitation_amplitude_Nm),
      bind("strategy.excitation_frequency", &Scenario::excitation_frequency_Hz),
      bind("disturbance.link", &Scenario::disturbance_link),
      bind("disturbance.force", &Scenario::disturbance_force_N),
      bind("disturbance.point", &Scenario::disturbance_point_m),
      bind("disturbance.torque", &Scenario::disturbance_torque_Nm),
      bind("disturbance.start", &Scenario::disturbance_start_s),
      bind("friction.viscous", &Scenario::friction_viscous_Nms_per_rad),
      bind("friction.coulomb", &Scenario::friction_coulomb_Nm),
      bind("friction.smoothing", &Scenario::friction_smoothing_rad_per_s),
      bind("observer.friction_scale", &Scenario::observer_friction_scale),
      bind("sensors.encoder_bits", &Scenario::sensors_encoder_bits),
      bind("sensors.velocity_filter", &Scenario::sensors_velocity_filter_Hz),
      bind("sensors.q_noise", &Scenario::sensors_q_noise_rad),
      bind("sensors.tau_noise", &Scenario::sensors_tau_noise_Nm),
      bind("sensors.seed", &Scenario::sensors_seed),
      bind("integrator", &Scenario::integrator),
      bind("integrator.accuracy", &Scenario::accuracy),
      bind("integrator.abs_tolerance", &Scenario::abs_tolerance),
      bind("integrator.max_step", &Scenario::max_step_s),
      bind("integrator.event_localization", &Scenario::event_localization_s),
  };
  return registry;
}

const Binding* findBinding(const std::string& name) {
  for (const Binding& b : bindings())
    if (name == b.name) return &b;
  return nullptr;
}

// A row without a binding is a programming error, not bad input.
const Binding& requireBinding(const OptionSpec& spec) {
  const Binding* b = findBinding(spec.name);
  if (!b)
    throw std::logic_error(std::string("option '") + spec.name +
                           "' of docs/options.md has no binding in experiments/scenario/options.cpp");
  return *b;
}

// ---------------------------------------------------------------------------
// Text helpers.

std::string quoted(const std::string& s) { return '"' + s + '"'; }

std::string formatNumber(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

const char* const kBoolWords[][2] = {{"true", "1"}, {"false", "0"}, {"1", "1"}, {"0", "0"},
                                     {"yes", "1"},  {"no", "0"},    {"on", "1"}, {"off", "0"}};

bool parseBool(const std::string& text, bool& v) {
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const auto& word : kBoolWords)
    if (lower == word[0]) {
      v = word[1][0] == '1';
      return true;
    }
  return false;
}

// "allowed: > 0 (N/m^n)", with the value count for vectors.
std::string allowedText(const OptionSpec& spec) {
  if (spec.type == OptionType::Bool) return "allowed: true, false, 1, 0, yes, no, on, off";
  std::string text = std::string("allowed: ") + spec.range_text;
  if (std::string(spec.unit) != "-") text += std::string(" (") + spec.unit + ")";
  if (spec.type == OptionType::Int) text += ", integer";
  if (spec.type == OptionType::DoubleVector)
    text += ", " + std::string(spec.broadcast ? "1 or " : "") + std::to_string(spec.count) +
            " comma-separated values";
  return text;
}

[[noreturn]] void fail(const OptionSpec& spec, const std::string& where, const std::string& detail) {
  throw OptionError(where + ": " + detail + "; " + allowedText(spec));
}

// ---------------------------------------------------------------------------
// Checks shared by parsing (text as typed) and validateScenario (stored values).

bool inRange(const OptionSpec& spec, double v) {
  bool above = spec.min_inclusive ? v >= spec.min : v > spec.min;
  bool below = spec.max_inclusive ? v <= spec.max : v < spec.max;
  return above && below;
}

// `shown` is the value as the user wrote it; `element` is 1-based, 0 for scalars.
void checkNumber(const OptionSpec& spec, double v, const std::string& shown, const std::string& where,
                 int element) {
  const std::string what = element ? "value " + std::to_string(element) + " (" + shown + ")" : shown;
  if (!std::isfinite(v)) fail(spec, where, what + " is not a finite number");
  if (!inRange(spec, v)) fail(spec, where, what + " is out of range");
  if (spec.type == OptionType::Int && v != std::trunc(v)) fail(spec, where, what + " is not an integer");
  // Held in an int field: an unbounded range (e.g. sensors.seed >= 0) still stops at INT_MAX.
  if (spec.type == OptionType::Int && std::abs(v) > std::numeric_limits<int>::max())
    fail(spec, where, what + " does not fit an int (|value| <= " + std::to_string(std::numeric_limits<int>::max()) + ")");
}

void checkString(const OptionSpec& spec, const std::string& v, const std::string& where) {
  if (spec.nonzero && v.empty()) fail(spec, where, "the value is empty");
  if (!*spec.choices) return;
  for (const std::string& choice : split(spec.choices, '|'))
    if (v == choice) return;
  fail(spec, where, quoted(v) + " is not allowed");
}

void checkNonzero(const OptionSpec& spec, const std::vector<double>& v, const std::string& shown,
                  const std::string& where) {
  if (spec.nonzero && std::all_of(v.begin(), v.end(), [](double x) { return x == 0.0; }))
    fail(spec, where, shown + " is zero");
}

// Integers are held in a double (exact up to 2^53) and range-checked to fit an int.
double parseScalar(const OptionSpec& spec, const std::string& text, const std::string& where, int element) {
  double v = 0.0;
  const NumberSyntax syntax = parseNumber(text, v);
  if (syntax != NumberSyntax::Ok) {
    const std::string what = element ? "value " + std::to_string(element) + " (" + quoted(text) + ")" : quoted(text);
    const bool huge = syntax == NumberSyntax::BeyondDouble;
    fail(spec, where, what + (huge ? " is beyond the range of a double" : " is not a number"));
  }
  checkNumber(spec, v, text, where, element);
  return v;
}

std::vector<double> parseVector(const OptionSpec& spec, const std::string& text, const std::string& where) {
  std::vector<std::string> parts = split(text, ',');
  const int n = static_cast<int>(parts.size());
  if (n != spec.count && !(spec.broadcast && n == 1))
    fail(spec, where, "got " + std::to_string(n) + (n == 1 ? " value (" : " values (") + quoted(text) + ")");
  std::vector<double> values;
  for (int i = 0; i < n; ++i) values.push_back(parseScalar(spec, trim(parts[i]), where, n == 1 ? 0 : i + 1));
  values.resize(spec.count, values.front());  // broadcast a single value
  checkNonzero(spec, values, text, where);
  return values;
}

void checkStored(const OptionSpec& spec, const AttributeValue& value) {
  const std::string where = spec.name;
  if (spec.type == OptionType::String) return checkString(spec, std::get<std::string>(value), where);
  if (spec.type == OptionType::Bool) return;
  if (spec.type != OptionType::DoubleVector) {
    double v = std::get<double>(value);
    return checkNumber(spec, v, formatNumber(v), where, 0);
  }
  const auto& v = std::get<std::vector<double>>(value);
  std::string shown;
  for (std::size_t i = 0; i < v.size(); ++i) {
    checkNumber(spec, v[i], formatNumber(v[i]), where, static_cast<int>(i) + 1);
    shown += (i ? "," : "") + formatNumber(v[i]);
  }
  checkNonzero(spec, v, shown, where);
}

// ---------------------------------------------------------------------------
// Help text.

std::string valueName(const OptionSpec& spec) {
  switch (spec.type) {
    case OptionType::Double: return "NUM";
    case OptionType::Int: return "INT";
    case OptionType::Bool: return "BOOL";
    case OptionType::String: return "TEXT";
    case OptionType::DoubleVector: break;
  }
  return spec.count <= 3 ? "V1,..,V" + std::to_string(spec.count) : "V1,...,V" + std::to_string(spec.count);
}

std::string helpText(const OptionSpec& spec) {
  std::string text = spec.description;
  if (std::string(spec.unit) != "-") text += std::string(" [") + spec.unit + "]";
  const std::string def = *spec.default_text ? spec.default_text : "\"\"";
  return text + "; default " + def + "; " + allowedText(spec);
}

// ---------------------------------------------------------------------------
// INI files (Boost.Program_options config-file syntax), read line by line so
// that every error names the file and line.

// Unknown keys, repeated keys and bad values of table options, with file:line.
void checkIniEntries(const std::string& path, const std::vector<IniEntry>& entries,
                     const po::options_description& desc) {
  std::map<std::string, int> first_line;
  for (const IniEntry& e : entries) {
    const std::string where = path + ":" + std::to_string(e.line);
    if (!desc.find_nothrow(e.key, false)) throw OptionError(where + ": unknown option '" + e.key + "'");
    auto [it, fresh] = first_line.emplace(e.key, e.line);
    if (!fresh)
      throw OptionError(where + ": " + e.key + " is given twice (first on line " + std::to_string(it->second) + ")");
    if (const OptionSpec* spec = findOption(e.key)) parseOptionValue(*spec, e.value, where + ": " + e.key);
  }
}

// C++17 cannot list a struct's fields, so a field added to Scenario without a
// row would go unnoticed (not parsed, not in the HDF5 attributes). Instead:
// sort the bound fields by offset; any gap wider than the next field's
// alignment padding holds an unbound field. (A field small enough to sit in
// padding, e.g. a bool after a bool, escapes; every other one is caught.)
std::vector<std::string> unboundScenarioBytes() {
  std::vector<const Binding*> fields;
  for (const Binding& b : bindings()) fields.push_back(&b);
  std::sort(fields.begin(), fields.end(), [](const Binding* a, const Binding* b) { return a->offset < b->offset; });
  std::vector<std::string> errors;
  std::size_t end = 0;  // end of the previous bound field
  const char* previous = "the start";
  auto check = [&](std::size_t next_offset, std::size_t next_align, const std::string& next) {
    if (next_offset >= end + next_align)
      errors.push_back("Scenario has " + std::to_string(next_offset - end) + " unbound bytes between " + previous +
                       " and " + next + ": a field without a row in docs/options.md?");
  };
  for (const Binding* b : fields) {
    check(b->offset, b->align, b->name);
    end = std::max(end, b->offset + b->size);
    previous = b->name;
  }
  check(sizeof(Scenario), alignof(Scenario), "the end");
  return errors;
}

}  // namespace

// ---------------------------------------------------------------------------

const std::vector<OptionSpec>& optionTable() {
  static const std::vector<OptionSpec> table(std::begin(kGeneratedOptionTable), std::end(kGeneratedOptionTable));
  return table;
}

const OptionSpec* findOption(const std::string& name) {
  for (const OptionSpec& spec : optionTable())
    if (name == spec.name) return &spec;
  return nullptr;
}

AttributeValue parseOptionValue(const OptionSpec& spec, const std::string& text, const std::string& where) {
  const std::string t = trim(text);
  switch (spec.type) {
    case OptionType::Double:
    case OptionType::Int: return parseScalar(spec, t, where, 0);
    case OptionType::Bool: {
      bool b = false;
      if (!parseBool(t, b)) fail(spec, where, quoted(t) + " is not a bool");
      return b ? 1.0 : 0.0;
    }
    case OptionType::String: checkString(spec, t, where); return t;
    case OptionType::DoubleVector: return parseVector(spec, t, where);
  }
  throw std::logic_error("parseOptionValue: unknown option type");
}

po::options_description scenarioOptions() {
  po::options_description desc("Scenario options (docs/options.md)", 100, 50);
  for (const OptionSpec& spec : optionTable())
    desc.add_options()(spec.name, po::value<std::string>()->value_name(valueName(spec)), helpText(spec).c_str());
  return desc;
}

po::variables_map parseCommandLine(int argc, const char* const argv[], const po::options_description& desc) {
  // No abbreviations: a prefix that is unique today may not be once options are added.
  const int style = po::command_line_style::default_style & ~po::command_line_style::allow_guessing;
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(argc, argv).options(desc).style(style).run(), vm);
  } catch (const po::error& e) {
    throw OptionError(e.what());
  }
  return vm;
}

void storeConfigFile(const std::string& ini_path, const po::options_description& desc, po::variables_map& vm) {
  const std::vector<IniEntry> entries = readIni(ini_path);
  checkIniEntries(ini_path, entries, desc);
  po::parsed_options parsed(&desc);
  for (const IniEntry& e : entries) parsed.options.emplace_back(e.key, std::vector<std::string>{e.value});
  try {
    po::store(parsed, vm);  // keeps what vm already holds: the command line wins
  } catch (const po::error& e) {
    throw OptionError(ini_path + ": " + e.what());
  }
}

void applyOptions(const po::variables_map& vm, Scenario& s) {
  for (const OptionSpec& spec : optionTable()) {
    auto it = vm.find(spec.name);
    if (it == vm.end() || it->second.empty() || it->second.defaulted()) continue;
    const std::string* text = boost::any_cast<std::string>(&it->second.value());
    if (!text) throw std::logic_error(std::string("option '") + spec.name + "' is not registered as a string");
    requireBinding(spec).set(s, parseOptionValue(spec, *text, std::string("--") + spec.name));
  }
  validateScenario(s);
}

Scenario loadScenarioFile(const std::string& ini_path) {
  const po::options_description desc = scenarioOptions();
  po::variables_map vm;
  storeConfigFile(ini_path, desc, vm);
  Scenario s;
  try {
    applyOptions(vm, s);  // values were checked with their lines; only cross-field rules can fail
  } catch (const OptionError& e) {
    throw OptionError(ini_path + ": " + e.what());
  }
  return s;
}

void setOption(Scenario& s, const std::string& name, const std::string& value_text) {
  const OptionSpec* spec = findOption(name);
  if (!spec) throw OptionError("unknown option '" + name + "'");
  requireBinding(*spec).set(s, parseOptionValue(*spec, value_text, name));
}

void validateScenario(Scenario& s) {
  // Fields may have been set in code, not only through the parser.
  for (const OptionSpec& spec : optionTable()) checkStored(spec, requireBinding(spec).get(s));
  if (s.name.find('/') != std::string::npos)
    throw OptionError("name: " + quoted(s.name) + " contains '/'; allowed: non-empty, no / (HDF5 group name)");
  s.line_direction.normalize();  // nonzero was checked above
  // The controller holds its torque over a period; a longer step would skip ticks.
  const double period = s.controlPeriod();
  if (s.max_step_s > 0.0 && s.max_step_s > period * (1.0 + 1e-12))
    throw OptionError("integrator.max_step: " + formatNumber(s.max_step_s) +
                      " s is longer than one control period (1/control.rate = " + formatNumber(period) +
                      " s); allowed: 0 (one period) or <= " + formatNumber(period) + " s");
  // CVODE integrates y = (q, q̇) of the joints; it cannot project the rotor
  // constraints. The implicit armature is the same ODE, q̈ = (M + B)⁻¹(...).
  if ((s.integrator == "cvode" || s.integrator == "cvode-adams") && s.rotor_model != "implicit")
    throw OptionError("integrator: " + s.integrator + " cannot project the constraints of plant.rotor_model " +
                      quoted(s.rotor_model) + "; allowed with cvode: plant.rotor_model implicit (the same ODE)");
  // The paper's ordering of the thresholds (sec. V): r_relax > max r_low, r_abort > r_relax.
  const double low = s.detectionThresholds().maxCoeff();
  if (s.r_relax_Nm > 0.0 && !(s.r_relax_Nm > low))
    throw OptionError("monitor.r_relax: " + formatNumber(s.r_relax_Nm) +
                      " N*m; allowed: 0 (none) or > max monitor.r_low (times monitor.r_low_scale) = " +
                      formatNumber(low) + " N*m");
  const double floor = s.r_relax_Nm > 0.0 ? s.r_relax_Nm : low;
  if (s.r_abort_Nm > 0.0 && !(s.r_abort_Nm > floor))
    throw OptionError("monitor.r_abort: " + formatNumber(s.r_abort_Nm) +
                      " N*m is not above monitor.r_relax (or max monitor.r_low) = " + formatNumber(floor) +
                      " N*m; allowed: 0 (none) or > " + formatNumber(floor) + " N*m");
  if (s.observer_filter == "explicit" && s.K_I_per_s.maxCoeff() * period >= 2.0)
    throw OptionError("observer.K_I: K_I/control.rate = " + formatNumber(s.K_I_per_s.maxCoeff() * period) +
                      " makes the explicit filter unstable; allowed: < 2 (or observer.filter exact|implicit)");
}

std::vector<std::pair<std::string, AttributeValue>> scenarioAttributes(const Scenario& s) {
  std::vector<std::pair<std::string, AttributeValue>> attributes;
  for (const OptionSpec& spec : optionTable()) attributes.emplace_back(spec.name, requireBinding(spec).get(s));
  return attributes;
}

std::vector<std::string> optionBindingErrors() {
  std::vector<std::string> errors;
  for (const OptionSpec& spec : optionTable()) {
    const Binding* b = findBinding(spec.name);
    if (!b)
      errors.push_back(std::string(spec.name) + ": row of docs/options.md without a binding");
    else if (b->type != spec.type || b->count != spec.count)
      errors.push_back(std::string(spec.name) + ": the row's type differs from the bound field's");
  }
  std::map<std::string, int> seen;
  for (const Binding& b : bindings()) {
    if (!findOption(b.name)) errors.push_back(std::string(b.name) + ": binding without a row in docs/options.md");
    if (++seen[b.name] == 2) errors.push_back(std::string(b.name) + ": bound twice");
  }
  for (const std::string& e : unboundScenarioBytes()) errors.push_back(e);
  return errors;
}

}  // namespace lwr
