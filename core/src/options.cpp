#include "gapless/options.h"

#include <cmath>
#include <cstdlib>

#include "format_number.h"
#include "gapless/json.h"

namespace gapless {

namespace {

// Choice options: the text of each enum value, in enum order.
struct ChoiceText {
  const char* name;
  int value;
};

const std::vector<ChoiceText>& choices_of(std::string_view flag) {
  static const std::vector<ChoiceText> methods = {
      {"auto", static_cast<int>(Method::Auto)},     {"pca", static_cast<int>(Method::Pca)},
      {"pca2013", static_cast<int>(Method::Pca2013)}, {"linear", static_cast<int>(Method::Linear)},
      {"spline", static_cast<int>(Method::Spline)}, {"rigid", static_cast<int>(Method::Rigid)},
      {"pattern", static_cast<int>(Method::Pattern)}, {"local", static_cast<int>(Method::Local)},
      {"blend", static_cast<int>(Method::Blend)}};
  static const std::vector<ChoiceText> strategies = {{"r1", static_cast<int>(Strategy::R1)},
                                                      {"r2", static_cast<int>(Strategy::R2)}};
  static const std::vector<ChoiceText> bases = {{"reference", static_cast<int>(Basis::Reference)},
                                                 {"invariant",
                                                  static_cast<int>(Basis::SignInvariant)}};
  static const std::vector<ChoiceText> signs = {{"maxabs", static_cast<int>(Signs::MaxAbsPositive)},
                                                 {"aligned", static_cast<int>(Signs::Aligned)}};
  static const std::vector<ChoiceText> solvers = {{"pca", static_cast<int>(Solver::Pca)},
                                                   {"ridge", static_cast<int>(Solver::Ridge)}};
  static const std::vector<ChoiceText> none;
  if (flag == "method") return methods;
  if (flag == "strategy") return strategies;
  if (flag == "basis") return bases;
  if (flag == "signs") return signs;
  if (flag == "solver") return solvers;
  return none;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

std::string choice_list(std::string_view flag) {
  std::string out;
  for (const ChoiceText& c : choices_of(flag)) out += (out.empty() ? "" : ", ") + std::string(c.name);
  return out;
}

std::vector<std::string> split_commas(std::string_view s) {
  std::vector<std::string> out;
  std::size_t a = 0;
  while (a <= s.size()) {
    std::size_t b = s.find(',', a);
    if (b == std::string_view::npos) b = s.size();
    if (b > a) out.emplace_back(s.substr(a, b - a));
    a = b + 1;
  }
  return out;
}

}  // namespace

const std::vector<OptionSpec>& option_specs() {
  using K = OptionKind;
  static const std::vector<OptionSpec> specs = {
      {"method", "method", K::Choice, "auto|pca|pca2013|linear|spline|rigid|pattern|local|blend",
       "the fill method"},
      {"validate", "validate", K::Switch, "",
       "self-validate single methods (--no-validate skips it; auto always validates)"},
      {"seed", "seed", K::Whole, "", "self-validation positions"},
      {"validation-positions", "validationPositions", K::Whole, "",
       "simulated gaps per real gap (1-20)"},
      {"strategy", "strategy", K::Choice, "r1|r2", "pca strategy"},
      {"near", "near", K::Names, "", "pca2013: the nearest neighbours"},
      {"second", "second", K::Names, "", "pca2013: the second-nearest neighbours"},
      {"near-weight", "nearWeight", K::Number, "", "pca2013: weight of the nearest neighbours"},
      {"second-weight", "secondWeight", K::Number, "",
       "pca2013: weight of the second-nearest neighbours"},
      {"sigma", "sigmaMm", K::Number, "", "pca distance weight scale (mm)"},
      {"gapped-weight", "gappedWeight", K::Number, "", "pca weight on the gapped marker"},
      {"distal-threshold", "distalThreshold", K::Number, "", "pca r2 distal threshold"},
      {"min-cum-sv", "minCumSv", K::Number, "", "pca: singular-value share kept"},
      {"pcs", "numPcs", K::Whole, "", "pca2013: PCs kept"},
      {"basis", "basis", K::Choice, "reference|invariant", "pca change of basis"},
      {"signs", "signs", K::Choice, "maxabs|aligned", "PC sign convention"},
      {"solver", "solver", K::Choice, "pca|ridge",
       "local's reconstruction, and pca's inside blend and auto (and alone with --pca-as-auto)"},
      {"pca-as-auto", "pcaAsAuto", K::Switch, "",
       "pca R2 alone as auto runs it (by --solver, borders blended; off: the published R2)"},
      {"max-expected-error", "maxExpectedErrorMm", K::Number, "",
       "auto leaves gaps expected worse than this (mm)"},
      {"accept", "accept", K::Accepted, "",
       "auto fills these held gaps anyway (START: the report's 0-based start)"},
  };
  return specs;
}

const OptionSpec* option_by_flag(std::string_view flag) {
  if (flag.substr(0, 2) == "--") flag.remove_prefix(2);
  for (const OptionSpec& s : option_specs())
    if (flag == s.flag) return &s;
  return nullptr;
}

const OptionSpec* option_by_key(std::string_view key) {
  for (const OptionSpec& s : option_specs())
    if (key == s.key) return &s;
  return nullptr;
}

std::string set_option(FillOptions& o, const OptionSpec& spec, const OptionValue& v) {
  const std::string flag = spec.flag;
  const std::string name = "--" + flag;
  if (spec.kind == OptionKind::Choice) {
    const std::string text = lower(v.text);
    for (const ChoiceText& c : choices_of(flag)) {
      if (text != c.name) continue;
      if (flag == "method") o.method = static_cast<Method>(c.value);
      if (flag == "strategy") o.strategy = static_cast<Strategy>(c.value);
      if (flag == "basis") o.basis = static_cast<Basis>(c.value);
      if (flag == "signs") o.signs = static_cast<Signs>(c.value);
      if (flag == "solver") o.solver = static_cast<Solver>(c.value);
      return "";
    }
    return "unknown " + flag + " '" + v.text + "' (" + choice_list(flag) + ")";
  }
  if (spec.kind == OptionKind::Number || spec.kind == OptionKind::Whole) {
    const double x = v.number;
    if (!std::isfinite(x)) return name + " expects a number";
    if (spec.kind == OptionKind::Whole && (x < 0 || x != std::floor(x) || x > 2147483647))
      return name + " expects a whole number";
    if (flag == "seed") o.seed = static_cast<unsigned>(x);
    if (flag == "validation-positions") o.validation_positions = static_cast<int>(x);
    if (flag == "pcs") o.num_pcs = static_cast<int>(x);
    if (flag == "near-weight") o.near_weight = x;
    if (flag == "second-weight") o.second_weight = x;
    if (flag == "sigma") o.sigma_mm = x;
    if (flag == "gapped-weight") o.gapped_weight = x;
    if (flag == "distal-threshold") o.distal_threshold = x;
    if (flag == "min-cum-sv") o.min_cum_sv = x;
    if (flag == "max-expected-error") o.max_expected_error_mm = x;
    return "";
  }
  if (spec.kind == OptionKind::Switch) {
    if (flag == "validate") o.validate = v.on;
    if (flag == "pca-as-auto") o.pca_as_auto = v.on;
    return "";
  }
  if (spec.kind == OptionKind::Names) {
    if (flag == "near") o.near = v.names;
    if (flag == "second") o.second = v.names;
    return "";
  }
  for (const auto& a : v.accepted)
    if (a.first.empty() || a.second < 0) return name + " expects NAME@START with START >= 0";
  o.accept = v.accepted;
  return "";
}

std::string set_option_text(FillOptions& o, const OptionSpec& spec, std::string_view text) {
  OptionValue v;
  const std::string name = "--" + std::string(spec.flag);
  switch (spec.kind) {
    case OptionKind::Number:
    case OptionKind::Whole:
      if (!parse_decimal(text, &v.number))
        return name + " expects a number, got '" + std::string(text) + "'";
      break;
    case OptionKind::Choice:
      v.text = std::string(text);
      break;
    case OptionKind::Switch:
      v.on = text != "0";
      break;
    case OptionKind::Names:
      v.names = split_commas(text);
      break;
    case OptionKind::Accepted:
      for (const std::string& item : split_commas(text)) {
        const std::size_t at = item.rfind('@');
        double start = -1;
        if (at == std::string::npos || !parse_decimal(item.substr(at + 1), &start) ||
            start != std::floor(start))
          return name + " expects NAME@START (START the gap's 0-based first frame), got '" +
                 item + "'";
        v.accepted.push_back({item.substr(0, at), static_cast<int>(start)});
      }
      break;
  }
  return set_option(o, spec, v);
}

OptionValue get_option(const FillOptions& o, const OptionSpec& spec) {
  OptionValue v;
  const std::string flag = spec.flag;
  if (spec.kind == OptionKind::Choice) {
    int value = 0;
    if (flag == "method") value = static_cast<int>(o.method);
    if (flag == "strategy") value = static_cast<int>(o.strategy);
    if (flag == "basis") value = static_cast<int>(o.basis);
    if (flag == "signs") value = static_cast<int>(o.signs);
    if (flag == "solver") value = static_cast<int>(o.solver);
    for (const ChoiceText& c : choices_of(flag))
      if (c.value == value) v.text = c.name;
  }
  if (flag == "seed") v.number = o.seed;
  if (flag == "validation-positions") v.number = o.validation_positions;
  if (flag == "pcs") v.number = o.num_pcs;
  if (flag == "near-weight") v.number = o.near_weight;
  if (flag == "second-weight") v.number = o.second_weight;
  if (flag == "sigma") v.number = o.sigma_mm;
  if (flag == "gapped-weight") v.number = o.gapped_weight;
  if (flag == "distal-threshold") v.number = o.distal_threshold;
  if (flag == "min-cum-sv") v.number = o.min_cum_sv;
  if (flag == "max-expected-error") v.number = o.max_expected_error_mm;
  if (flag == "validate") v.on = o.validate;
  if (flag == "pca-as-auto") v.on = o.pca_as_auto;
  if (flag == "near") v.names = o.near;
  if (flag == "second") v.names = o.second;
  if (flag == "accept") v.accepted = o.accept;
  return v;
}

FillOptions default_options() { return FillOptions{}; }

std::string check_options(const FillOptions& o) {
  if (!(o.sigma_mm > 0) || !std::isfinite(o.sigma_mm))
    return "sigma must be a positive number of mm";
  if (!(o.gapped_weight > 0) || !std::isfinite(o.gapped_weight))
    return "the gapped-marker weight must be positive";
  if (!(o.distal_threshold > 0) || !std::isfinite(o.distal_threshold))
    return "the distal threshold must be positive";
  if (!(o.min_cum_sv > 0 && o.min_cum_sv <= 1)) return "min-cum-sv must be in (0, 1]";
  if (o.num_pcs < 1) return "the number of PCs must be at least 1";
  if (!(o.near_weight > 0) || !(o.second_weight > 0)) return "neighbour weights must be positive";
  if (!(o.max_expected_error_mm > 0))
    return "the expected-error limit must be a positive number of mm";
  if (o.validation_positions < 1 || o.validation_positions > 20)
    return "validation positions must be between 1 and 20";
  if ((!o.near.empty() || !o.second.empty()) && o.method != Method::Pca2013)
    return "near and second neighbours apply to method pca2013 only";
  if (o.pca_as_auto && (o.method != Method::Pca || o.strategy != Strategy::R2))
    return "--pca-as-auto applies to method pca, strategy r2 only";
  return "";
}

std::string options_usage() {
  const FillOptions d = default_options();
  std::string out;
  for (const OptionSpec& s : option_specs()) {
    std::string left = "  --" + std::string(s.flag);
    switch (s.kind) {
      case OptionKind::Number:
        left += " X";
        break;
      case OptionKind::Whole:
        left += " N";
        break;
      case OptionKind::Choice:
        left += std::string(s.choices).size() > 24 ? " M" : " " + std::string(s.choices);
        break;
      case OptionKind::Switch:
        left = "  --" + std::string(s.flag) + " / --no-" + s.flag;
        break;
      case OptionKind::Names:
        left += " NAME,NAME";
        break;
      case OptionKind::Accepted:
        left += " NAME@START,...";
        break;
    }
    const OptionValue v = get_option(d, s);
    std::string def;
    if (s.kind == OptionKind::Number || s.kind == OptionKind::Whole)
      def = format_shortest(v.number);
    else if (s.kind == OptionKind::Choice)
      def = v.text;
    else if (s.kind == OptionKind::Switch)
      def = v.on ? "on" : "off";
    if (left.size() < 38) left.resize(38, ' ');
    std::string help = s.help;
    if (s.kind == OptionKind::Choice && std::string(s.choices).size() > 24)
      help += " (" + choice_list(s.flag) + ")";
    out += left + " " + help + (def.empty() ? "" : "; default " + def) + "\n";
  }
  return out;
}

std::string options_json(const FillOptions& o) {
  std::string out = "{";
  bool first = true;
  for (const OptionSpec& s : option_specs()) {
    const OptionValue v = get_option(o, s);
    std::string value;
    switch (s.kind) {
      case OptionKind::Number:
      case OptionKind::Whole:
        value = format_shortest(v.number);
        break;
      case OptionKind::Choice:
        value = json_string(v.text);
        break;
      case OptionKind::Switch:
        value = v.on ? "true" : "false";
        break;
      case OptionKind::Names:
        value = "[";
        for (std::size_t i = 0; i < v.names.size(); ++i)
          value += (i ? "," : "") + json_string(v.names[i]);
        value += "]";
        break;
      case OptionKind::Accepted:
        value = "[";
        for (std::size_t i = 0; i < v.accepted.size(); ++i)
          value += std::string(i ? "," : "") + "{\"marker\":" + json_string(v.accepted[i].first) +
                   ",\"start\":" + std::to_string(v.accepted[i].second) + "}";
        value += "]";
        break;
    }
    out += (first ? "" : ",") + json_string(s.flag) + ":" + value;
    first = false;
  }
  return out + "}";
}

const char* method_name(Method method) {
  for (const ChoiceText& c : choices_of("method"))
    if (c.value == static_cast<int>(method)) return c.name;
  return "?";
}

bool parse_method(const std::string& text, Method* method) {
  for (const ChoiceText& c : choices_of("method"))
    if (text == c.name) {
      *method = static_cast<Method>(c.value);
      return true;
    }
  return false;
}

}  // namespace gapless
