// The settings tables: every setting goes from its flag to the options, to the model JSON and
// back, is a sweep key and a CSV column, is in --help, and is refused out of its range.
#include "armature/eval/score.h"
#include "armature/eval/sweep.h"
#include "armature/extract.h"
#include "armature/model_json.h"
#include "armature/synth/generate.h"
#include "settings_flags.h"

#include <gtest/gtest.h>

#include <cmath>

namespace armature {
namespace {

// A valid value other than the default's.
template <typename Options>
Json other_value(const Setting<Options>& s, const Options& defaults) {
  const Json d = s.get(defaults);
  switch (s.type) {
    case SettingType::kFlag:
      return !d.get<bool>();
    case SettingType::kChoice:
      for (const std::string& c : s.choices) {
        if (c != d.get<std::string>()) return c;
      }
      break;
    case SettingType::kInteger: {
      const long long v = d.get<long long>() + 1;
      return s.range.contains(static_cast<double>(v)) ? v : d.get<long long>() - 1;
    }
    case SettingType::kReal: {
      const double v = d.get<double>() * 0.75;
      return s.range.contains(v) ? v : d.get<double>() * 1.25;
    }
  }
  ADD_FAILURE() << s.key << ": no other value";
  return d;
}

// The command-line words that give `value`.
template <typename Options>
std::vector<std::string> words(const Setting<Options>& s, const Json& value) {
  if (s.type == SettingType::kFlag) return {value.get<bool>() ? s.flag() : "--no-" + s.flag().substr(2)};
  return {s.flag(), cli::default_text(value)};
}

template <typename Options>
Options parse_flags(const SettingsTable<Options>& table, std::vector<std::string> args) {
  CLI::App app{"test"};
  Options o;
  cli::add_setting_flags(&app, table, &o);
  args.insert(args.begin(), "test");
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  app.parse(static_cast<int>(argv.size()), argv.data());
  return o;
}

TEST(Settings, EveryExtractSettingRoundTripsFlagOptionsJsonOptions) {
  const ExtractOptions defaults;
  ASSERT_GE(extract_settings().size(), 9u);
  for (const Setting<ExtractOptions>& s : extract_settings()) {
    SCOPED_TRACE(s.key);
    const Json v = other_value(s, defaults);
    ASSERT_NE(v, s.get(defaults));
    const ExtractOptions from_flag = parse_flags(extract_settings(), words(s, v));
    EXPECT_EQ(s.get(from_flag), v);
    EXPECT_TRUE(from_flag.validate().empty()) << from_flag.validate();
    // Every other setting kept its default.
    for (const Setting<ExtractOptions>& t : extract_settings()) {
      if (t.key != s.key) {
        EXPECT_EQ(t.get(from_flag), t.get(defaults)) << t.key;
      }
    }
    if (!s.changes_result) {
      EXPECT_FALSE(settings_to_json(extract_settings(), from_flag).contains(s.key));
      continue;
    }
    // Through the model JSON, as `extract` writes it and `score` reads it.
    Model model;
    model.frames = 1;
    model.options = from_flag;
    const Model back = parse_model_json(model_to_json(model, false).dump(), "model.json");
    EXPECT_EQ(s.get(back.options), v);
    EXPECT_EQ(settings_to_json(extract_settings(), back.options), settings_to_json(extract_settings(), from_flag));
    // As a sweep method key, and as a column of the sweep CSV.
    ExtractOptions swept;
    eval::apply_method_settings(Json{{s.key, v}}, "methods.m", &swept);
    EXPECT_EQ(s.get(swept), v);
    EXPECT_NE(("," + eval::csv_header() + ",").find("," + s.key + ","), std::string::npos);
    // As the gate's --set KEY=VALUE.
    ExtractOptions set;
    eval::apply_method_setting_text(s.key, s.type == SettingType::kFlag ? (v.get<bool>() ? "true" : "false")
                                                                        : cli::default_text(v),
                                    "--set", &set);
    EXPECT_EQ(s.get(set), v);
  }
}

// Each setting from its flag to the options, every other one left at its default.
template <typename Options>
void expect_flags_reach_the_options(const SettingsTable<Options>& table) {
  const Options defaults{};
  for (const Setting<Options>& s : table) {
    SCOPED_TRACE(s.key);
    const Json v = other_value(s, defaults);
    const Options o = parse_flags(table, words(s, v));
    EXPECT_EQ(s.get(o), v);
    EXPECT_EQ(validate_settings(table, o), "");
    for (const Setting<Options>& t : table) {
      if (t.key != s.key) {
        EXPECT_EQ(t.get(o), t.get(defaults)) << t.key;
      }
    }
  }
}

TEST(Settings, EverySynthAndScoreSettingGoesFromItsFlagToTheOptions) {
  ASSERT_GE(synth::synth_settings().size(), 11u);
  expect_flags_reach_the_options(synth::synth_settings());
  ASSERT_EQ(eval::score_settings().size(), 2u);
  expect_flags_reach_the_options(eval::score_settings());
}

template <typename Options>
void expect_in_help(const SettingsTable<Options>& table) {
  CLI::App app{"test"};
  Options o;
  cli::add_setting_flags(&app, table, &o);
  const std::string help = app.help();
  for (const Setting<Options>& s : table) {
    EXPECT_NE(help.find(s.flag()), std::string::npos) << s.key;
    if (!s.unit.empty()) {
      EXPECT_NE(help.find(s.unit), std::string::npos) << s.key;
    }
    if (s.type == SettingType::kReal || s.type == SettingType::kInteger) {
      EXPECT_NE(help.find(s.range.text()), std::string::npos) << s.key;
    }
  }
}

TEST(Settings, EverySettingIsInTheHelpWithItsUnitAndRange) {
  expect_in_help(extract_settings());
  expect_in_help(synth::synth_settings());
  expect_in_help(eval::score_settings());
}

TEST(Settings, ValuesOutsideTheRangeOrOfTheWrongTypeAreRefusedNamingTheKey) {
  for (const Setting<ExtractOptions>& s : extract_settings()) {
    SCOPED_TRACE(s.key);
    std::vector<Json> bad = {Json("x"), Json(nullptr)};
    if (s.type == SettingType::kReal || s.type == SettingType::kInteger) {
      bad.push_back(std::isfinite(s.range.hi) ? s.range.hi + 1 : NAN);
      bad.push_back(s.range.lo - 1);
    }
    if (s.type == SettingType::kInteger) bad.push_back(s.range.lo + 0.5);
    if (s.type == SettingType::kInteger) bad.push_back(Json(uint64_t{1} << 40));
    if (s.type == SettingType::kFlag) bad.push_back(1);
    for (const Json& v : bad) {
      ExtractOptions o;
      try {
        apply_setting(extract_settings(), s.key, v, "where", &o);
        ADD_FAILURE() << "accepted " << v.dump();
      } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()).rfind("where: " + s.key + ":", 0), 0u) << e.what();
      }
    }
  }
  ExtractOptions o;
  EXPECT_THROW(apply_setting(extract_settings(), "eps_q", Json(1), "where", &o), Error);
}

TEST(Settings, ValidateReportsEveryViolation) {
  ExtractOptions o;
  o.filter.max_length_variation = -1;
  o.hypotheses.num_windows = 0;
  o.num_threads = -2;
  const std::string e = o.validate();
  for (const char* key : {"eps_r:", "windows:", "threads:"}) EXPECT_NE(e.find(key), std::string::npos) << e;
}

TEST(Settings, ThreadCountZeroIsEveryCore) {
  EXPECT_GE(thread_count(0), 1);
  EXPECT_EQ(thread_count(3), 3);
}

}  // namespace
}  // namespace armature
