// `armature hopkins DIR... [-o TABLE.md]`: misclassification on Hopkins 155 sequences, every method.
#include "commands.h"
#include "settings_flags.h"

#include "armature/eval/hopkins.h"
#include "armature/eval/sweep.h"
#include "armature/eval/score.h"
#include "armature/extract.h"
#include "armature/json.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <numeric>
#include <sstream>
#include <tuple>

namespace armature::cli {
namespace {

struct HopkinsArgs {
  std::vector<std::string> dirs;
  std::string output = "results/hopkins155.md";
  int threads = 0;
  ExtractOptions options;  // the `default` columns': the defaults, or as the settings flags say
  std::vector<std::string> only;     // the built-in columns to run (their names with '-' for ' '), or all
  std::vector<std::string> methods;  // NAME=JSON: the user's, as a sweep config's "methods" has them
};

// The peers' means per category and number of groups (../shared/data/*/PROVENANCE.md): every one
// is told the number of groups.
struct Peer {
  const char* name;
  double checkerboard2, checkerboard3, articulated2, articulated3;
};
constexpr Peer kPeers[] = {{"GPCA", 6.22, 32.87, 2.88, 16.85},   {"LSA", 2.64, 5.89, 4.10, 7.25},
                           {"RANSAC", 6.35, 27.25, 8.96, 23.14}, {"LRSSC", 0.42, 1.39, 12.99, 20.01},
                           {"RSIM", 1.02, 0.59, 0.77, 0.33},     {"SSC (re-implementation)", 2.89, 6.62, 1.38, 1.59}};

struct Outcome {
  double parts = 0, trees = 0;  // misclassification with parts or kinematic trees as labels
  double unassigned = 0, split = 0, mixed = 0;  // where the misclassified points are, by parts
  double seconds = 0;           // the method's, wall clock
  int num_parts = 0, num_trees = 0;
};

// A column of the table: a method (sweep.h; the peers' parts given joints by the same joint
// stages, model_of_partition), told the number of groups or not.
struct Method {
  std::string name;
  eval::MethodSpec spec;
  bool user = false;  // named by the user (--method), whose name is the label
  std::string label() const { return user ? name : name + (spec.told ? " told" : ""); }
  std::string flag_name() const {  // the label as --only takes it
    std::string s = label();
    std::replace(s.begin(), s.end(), ' ', '-');
    return s;
  }
};

// A column of the user's: --method NAME=JSON, JSON being what a sweep config's "methods" holds
// under NAME (sweep.h). A command method is told iff its arguments ask for {groups}.
Method user_method(const std::string& text) {
  eval::MethodSpec spec = eval::parse_method_flag(text);
  Method m{spec.name, std::move(spec), true};
  if (m.spec.kind == eval::MethodKind::kOracle) throw Error("--method " + m.name + ": the oracle needs a synthetic truth");
  if (m.spec.kind == eval::MethodKind::kCommand) {
    m.spec.told = std::any_of(m.spec.command.begin(), m.spec.command.end(),
                              [](const std::string& a) { return a.find("{groups}") != std::string::npos; });
  }
  return m;
}

// Labels per point: the model's parts, and the trees of its kinematic forest.
Outcome evaluate(const eval::HopkinsSequence& seq, const Method& method) {
  const auto start = std::chrono::steady_clock::now();
  Model model;
  try {
    model = method.spec.kind == eval::MethodKind::kCommand
                ? eval::command_model(method.spec, seq.tracks, seq.groups, seq.name)
                : eval::method_model(method.spec, seq.tracks, method.spec.told ? seq.groups : 0, 1, method.spec.options);
  } catch (const Error& e) {
    throw Error(seq.name + ", method " + method.label() + ": " + e.what());
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::vector<int> tree_of(model.parts.size());
  std::iota(tree_of.begin(), tree_of.end(), 0);
  std::function<int(int)> root = [&](int p) { return tree_of[p] == p ? p : tree_of[p] = root(tree_of[p]); };
  for (const auto& [a, b] : model.tree) tree_of[root(b)] = root(a);
  std::vector<int> by_part(seq.labels.size(), -1), by_tree(seq.labels.size(), -1);
  for (const ModelPart& part : model.parts) {
    for (int id : part.points) {
      by_part[id] = part.id;
      by_tree[id] = root(part.id);
    }
  }
  Outcome o;
  o.seconds = seconds;
  const eval::LabelAgreement by_parts = eval::compare_labels(seq.labels, by_part);
  o.parts = by_parts.misclassification;
  o.unassigned = by_parts.unassigned;
  o.split = by_parts.split;
  o.mixed = by_parts.mixed;
  o.trees = eval::compare_labels(seq.labels, by_tree).misclassification;
  o.num_parts = static_cast<int>(model.parts.size());
  for (size_t p = 0; p < model.parts.size(); ++p) o.num_trees += root(static_cast<int>(p)) == static_cast<int>(p);
  return o;
}

std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}
std::string pct(double v) { return fixed(100 * v, 1); }

double mean_of(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); }
double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : (v[h - 1] + v[h]) / 2;
}

// The column groups of the summaries: each category present, then "all"; in each, two groups,
// three groups and every sequence ("any").
struct Column {
  std::string category;  // or "all"
  int groups;            // 0: any
  std::string heading() const { return category + " " + (groups ? std::to_string(groups) + " groups" : "all"); }
};

void run_hopkins(const HopkinsArgs& args) {
  const std::vector<Method> methods = [&] {
    auto of = [](const std::string& name, const std::string& kind, bool told) {
      Method m{name, eval::method_of_kind(kind, name)};
      m.spec.told = told;
      return m;
    };
    auto extracting = [&](const std::string& name, const ExtractOptions& options, bool told) {
      Method m = of(name, "extract", told);
      m.spec.options = options;
      return m;
    };
    // Told under the affine model, stage 5b groups by the ordered residual kernel (motion.h).
    ExtractOptions affine = args.options;
    affine.motion.model = MotionModel::kAffine;
    std::vector<Method> m = {extracting("paper", ExtractOptions::paper(), false),
                             extracting("default", args.options, false),
                             extracting("default", args.options, true),
                             extracting("affine", affine, true),
                             of("ssc", "ssc", true),
                             of("ransac", "ransac", false),
                             of("ransac", "ransac", true),
                             of("baseline-threshold", "baseline-threshold", false),
                             of("baseline-triangles", "baseline-triangles", false)};
    if (!args.only.empty()) {
      m = only_named(m, args.only, [](const Method& x) { return x.flag_name(); }, "--only: no column ",
                     "expected some of");
    }
    for (const std::string& text : args.methods) {
      Method user = user_method(text);
      if (std::any_of(m.begin(), m.end(), [&](const Method& x) { return x.label() == user.label(); })) {
        throw Error("--method " + user.name + ": a column of that name is already in the table");
      }
      m.push_back(std::move(user));
    }
    for (Method& method : m) method.spec.options.num_threads = args.threads;
    return m;
  }();
  const std::vector<std::string> category_order = {"checkerboard", "traffic", "articulated"};
  std::map<std::string, std::vector<eval::HopkinsSequence>> by_category;
  for (const std::string& dir : args.dirs) {
    for (eval::HopkinsSequence& seq : eval::read_hopkins_dir(dir)) {
      by_category[eval::hopkins_category(seq.name)].push_back(std::move(seq));
    }
  }
  std::vector<std::string> categories;
  for (const std::string& c : category_order) {
    if (by_category.count(c)) categories.push_back(c);
  }
  std::vector<Column> columns;
  for (const std::string& c : categories) {
    for (int g : {2, 3, 0}) columns.push_back({c, g});
  }
  if (categories.size() > 1) {
    for (int g : {2, 3, 0}) columns.push_back({"all", g});
  }
  std::string sources;
  for (const std::string& d : args.dirs) sources += " " + d;
  if (!args.only.empty()) {
    sources += " --only ";
    for (size_t k = 0; k < args.only.size(); ++k) sources += (k ? "," : "") + args.only[k];
  }
  for (const std::string& text : args.methods) sources += " --method '" + text + "'";
  std::ostringstream md;
  md << "# Hopkins 155\n\n"
     << "Generated by `armature hopkins" << sources << "`. Misclassification (%) after the best "
     << "one-to-one matching of found labels to the motion groups; points left unassigned count as "
     << "misclassified. *parts*: every rigid part is a label (a group split into several parts "
     << "loses all but one); *trees*: every tree of the kinematic forest is a label. Categories "
     << "follow the sequence names. `paper` is `--paper`, `default` the defaults (one setting for "
     << "every sequence), `ssc` Sparse Subspace Clustering (lib/include/armature/ssc.h, the authors' "
     << "settings), `ransac` sequential RANSAC of planar rigid motions (lib/include/armature/ransac.h) "
     << "and the paper's two baselines of its Fig. 4 (`baseline-threshold`: the paper's parts with a global "
     << "threshold on the triangles' dissimilarity; `baseline-triangles`: the paper's parts, joints where a "
     << "triangle has two rigid edges and one that is not, hence other trees), "
     << "all run here in the same process; *told* methods are given each sequence's number of groups "
     << "(`extract --groups K`), the others find it. `ssc` needs it, `paper` and the baselines cannot use it. The peers' "
     << "groups get joints from armature's joint stages, hence their trees. Hopkins labels motion "
     << "groups, not joints, so joints are not scored here.";
  for (const Method& m : methods) {
    if (m.user) md << " `" << m.name << "` is the user's method (`--method`)" << (m.spec.told ? ", told" : "") << ".";
  }
  md << "\n\n";
  // (column heading, method label, "parts" | "trees" | "seconds") -> one value per sequence.
  std::map<std::tuple<std::string, std::string, std::string>, std::vector<double>> values;
  for (const std::string& category : categories) {
    md << "## " << category << "\n\n| sequence | groups | points | frames |";
    for (const Method& m : methods) md << " " << m.label() << ": parts | % by parts | % by trees |";
    md << "\n|---|---|---|---|";
    for (size_t m = 0; m < methods.size(); ++m) md << "---|---|---|";
    md << "\n";
    for (const eval::HopkinsSequence& seq : by_category[category]) {
      md << "| " << seq.name << " | " << seq.groups << " | " << seq.tracks.num_points() << " | "
         << seq.tracks.num_frames;
      const bool official = seq.name != "dancing";
      for (const Method& m : methods) {
        const Outcome o = evaluate(seq, m);
        md << " | " << o.num_parts << " | " << pct(o.parts) << " | " << pct(o.trees);
        if (!official) continue;
        for (const Column& c : columns) {
          if ((c.category != "all" && c.category != category) || (c.groups != 0 && c.groups != seq.groups)) continue;
          values[{c.heading(), m.label(), "parts"}].push_back(o.parts);
          values[{c.heading(), m.label(), "trees"}].push_back(o.trees);
          values[{c.heading(), m.label(), "seconds"}].push_back(o.seconds);
          values[{c.heading(), m.label(), "unassigned"}].push_back(o.unassigned);
          values[{c.heading(), m.label(), "split"}].push_back(o.split);
          values[{c.heading(), m.label(), "mixed"}].push_back(o.mixed);
        }
      }
      md << " |\n";
      std::cerr << "hopkins: " << category << "/" << seq.name << " done\n";
    }
    md << "\n";
  }
  if (by_category.count("articulated")) {
    md << "`dancing` (articulated) is not in the official 155 list and is left out of the summaries.\n\n";
  }
  auto header = [&](const std::string& first) {
    md << "| " << first << " |";
    for (const Column& c : columns) {
      md << " " << c.heading() << " (" << values[{c.heading(), methods.front().label(), "parts"}].size() << ") |";
    }
    md << "\n|---|";
    for (size_t c = 0; c < columns.size(); ++c) md << "---|";
    md << "\n";
  };
  auto summary = [&](const std::string& title, const std::string& by, bool median, bool literature) {
    md << "## " << title << "\n\n";
    header("method");
    for (const Method& m : methods) {
      md << "| " << m.label() << " |";
      for (const Column& c : columns) {
        const auto& v = values[{c.heading(), m.label(), by}];
        md << " " << (v.empty() ? std::string("–") : pct(median ? median_of(v) : mean_of(v))) << " |";
      }
      md << "\n";
    }
    if (!literature) return;
    for (const Peer& p : kPeers) {
      md << "| " << p.name << " (literature, told) |";
      for (const Column& c : columns) {
        const double v = c.category == "checkerboard" ? (c.groups == 2 ? p.checkerboard2 : p.checkerboard3)
                                                      : (c.groups == 2 ? p.articulated2 : p.articulated3);
        const bool known = (c.category == "checkerboard" || c.category == "articulated") && c.groups != 0;
        md << " " << (known ? fixed(v, 2) : std::string("–")) << " |";
      }
      md << "\n";
    }
    md << "\nRows marked *literature* are figures measured elsewhere (PROVENANCE.md beside the data), of "
          "motion segmentation methods told the number of groups.\n";
  };
  summary("Mean misclassification by parts (%)", "parts", false, true);
  md << "\n## Where the misclassified points are, by parts (mean %: unassigned / split / mixed)\n\n"
     << "The mean above in three shares that add up to it: points left *unassigned*; points in a part "
        "*split* off their group (the matching pairs it with no group: over-segmentation); points "
        "*mixed* into a part paired with another group (groups merged, or a part taking another "
        "group's points).\n\n";
  header("method");
  for (const Method& m : methods) {
    md << "| " << m.label() << " |";
    for (const Column& c : columns) {
      const auto& u = values[{c.heading(), m.label(), "unassigned"}];
      md << " "
         << (u.empty() ? std::string("–")
                       : pct(mean_of(u)) + " / " + pct(mean_of(values[{c.heading(), m.label(), "split"}])) + " / " +
                             pct(mean_of(values[{c.heading(), m.label(), "mixed"}])))
         << " |";
    }
    md << "\n";
  }
  md << "\n";
  summary("Median misclassification by parts (%)", "parts", true, false);
  md << "\n";
  summary("Mean misclassification by trees (%)", "trees", false, false);
  md << "\n## Seconds per sequence (mean, this run, "
     << (args.threads == 0 ? std::string("every core") : std::to_string(args.threads) + " thread(s)") << ")\n\n";
  header("method");
  for (const Method& m : methods) {
    md << "| " << m.label() << " |";
    for (const Column& c : columns) {
      const auto& v = values[{c.heading(), m.label(), "seconds"}];
      md << " " << (v.empty() ? std::string("–") : fixed(mean_of(v), 4)) << " |";
    }
    md << "\n";
  }
  const Column& every = columns[columns.size() - 1];
  const auto& fast = values[{every.heading(), "default", "seconds"}];
  const auto& slow = values[{every.heading(), "ssc told", "seconds"}];
  if (!fast.empty() && !slow.empty()) {
    std::vector<double> ratio(fast.size());
    for (size_t k = 0; k < fast.size(); ++k) ratio[k] = slow[k] / fast[k];
    md << "\n`ssc told` takes " << fixed(median_of(ratio), 0) << "× the time of `default` per sequence (median over "
       << ratio.size() << " sequences; " << fixed(*std::min_element(ratio.begin(), ratio.end()), 0) << "× to "
       << fixed(*std::max_element(ratio.begin(), ratio.end()), 0) << "×).\n";
  }
  write_text_file_atomic(args.output, md.str());
  std::cout << md.str() << "wrote " << args.output << "\n";
}

}  // namespace

void add_hopkins_command(CLI::App& app) {
  const auto [cmd, args] = add_command<HopkinsArgs>(
      app, "hopkins", "Extract every Hopkins 155 sequence under DIR and tabulate misclassification "
                      "against its motion groups, beside the known methods' figures",
                      run_hopkins);
  cmd->add_option("dirs", args->dirs,
                  "Directories of <name>/<name>_truth.mat sequences; each sequence is tabulated in "
                  "its category (checkerboard, traffic or articulated), known from its name")
      ->required();
  cmd->add_option("-o,--output", args->output, "Markdown table to write")->capture_default_str();
  add_threads_flag(cmd, &args->threads, "each extraction");
  cmd->add_option("--only", args->only,
                  "Run only these of the table's own columns, comma-separated: paper, default, default-told, affine-told, "
                  "ssc-told, ransac, ransac-told, baseline-threshold, baseline-triangles (default: all)")
      ->delimiter(',');
  cmd->add_option("--method", args->methods,
                  "NAME=JSON: a column of your own, JSON as a sweep config's \"methods\" holds it, e.g. "
                  "mine='{\"method\": \"command\", \"command\": [\"python3\", \"mine.py\", \"{tracks}\", "
                  "\"{model}\"]}' (run without a shell; {groups}, if given, becomes the sequence's number of groups "
                  "and makes the column told) or fine='{\"merge_scale\": 2}'; repeatable. A method that fails on "
                  "a sequence stops the table with its message");
  add_setting_flags(cmd, extract_settings(), &args->options, "Settings of the default column", true);
}

}  // namespace armature::cli
