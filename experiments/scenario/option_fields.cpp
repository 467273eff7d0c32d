#include "experiments/scenario/option_fields.h"

#include <algorithm>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string_view>
#include <unordered_map>

namespace lwr {
namespace {

// The option type of each C++ field type, and its conversion to and from
// the parser's AttributeValue.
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

// Calls act(field) on the one field named like `spec`, after checking that
// its C++ type is the row's type. A row without such a field is a
// programming error (the generator and Scenario::visit disagree), not input.
template <class S, class Act>
void withField(S& s, const OptionSpec& spec, Act&& act) {
  int found = 0;
  s.visit([&](const char* name, auto& field) {
    using T = std::remove_const_t<std::remove_reference_t<decltype(field)>>;
    if (std::strcmp(name, spec.name) != 0) return;  // no std::string: validateScenario looks up every row
    if (FieldTraits<T>::type != spec.type || FieldTraits<T>::count != spec.count)
      throw std::logic_error(std::string("option '") + spec.name + "': its field's type differs from the row's");
    act(field);
    ++found;
  });
  if (found != 1)
    throw std::logic_error(std::string("option '") + spec.name + "' of docs/options.md reaches " +
                           std::to_string(found) + " Scenario fields (Scenario::visit)");
}

}  // namespace

AttributeValue getField(const Scenario& s, const OptionSpec& spec) {
  AttributeValue value;
  withField(s, spec, [&](const auto& field) {
    using T = std::remove_const_t<std::remove_reference_t<decltype(field)>>;
    value = FieldTraits<T>::get(field);
  });
  return value;
}

void forEachField(const Scenario& s, const std::function<void(const OptionSpec&, const AttributeValue&)>& act) {
  static const std::unordered_map<std::string_view, const OptionSpec*> by_name = [] {
    std::unordered_map<std::string_view, const OptionSpec*> m;
    for (const OptionSpec& spec : optionTable()) m.emplace(spec.name, &spec);
    return m;
  }();
  std::size_t visited = 0;
  s.visit([&](const char* name, const auto& field) {
    using T = std::remove_const_t<std::remove_reference_t<decltype(field)>>;
    const auto it = by_name.find(name);
    if (it == by_name.end()) throw std::logic_error(std::string("Scenario field '") + name + "' has no row");
    const OptionSpec& spec = *it->second;
    if (FieldTraits<T>::type != spec.type || FieldTraits<T>::count != spec.count)
      throw std::logic_error(std::string("option '") + spec.name + "': its field's type differs from the row's");
    act(spec, FieldTraits<T>::get(field));
    ++visited;
  });
  require(visited == optionTable().size(), "forEachField: the Scenario's fields and the option rows differ");
}

void setField(Scenario& s, const OptionSpec& spec, const AttributeValue& value) {
  if (std::string(spec.name) == "monitor.r_low") s.r_low_given = true;
  withField(s, spec, [&](auto& field) {
    using T = std::remove_reference_t<decltype(field)>;
    FieldTraits<T>::set(field, value);
  });
}

std::set<std::string> changedOptions(const Scenario& s, std::initializer_list<const char*> prefixes) {
  // Every row's default, parsed once.
  static const std::map<std::string, AttributeValue> defaults = [] {
    std::map<std::string, AttributeValue> m;
    for (const OptionSpec& spec : optionTable()) m.emplace(spec.name, parseOptionValue(spec, spec.default_text, spec.name));
    return m;
  }();
  std::set<std::string> out;
  forEachField(s, [&](const OptionSpec& spec, const AttributeValue& value) {
    const std::string name = spec.name;
    if (std::none_of(prefixes.begin(), prefixes.end(), [&](const char* p) { return name.rfind(p, 0) == 0; })) return;
    const auto it = defaults.find(name);
    if (it != defaults.end() && !(it->second == value)) out.insert(name);
  });
  return out;
}

}  // namespace lwr
