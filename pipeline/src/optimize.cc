#include "ge/pipeline/optimize.h"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <map>
#include <nlohmann/json.hpp>
#include <nlopt.hpp>
#include <tuple>
#include <utility>

#include "ge/core/error.h"
#include "ge/core/gripper_file.h"
#include "ge/metrics/jaw_indices.h"
#include "ge/pipeline/evaluation.h"
#include "ge/pipeline/run_json.h"
#include "ge/store/store.h"

namespace ge::pipeline {
namespace {

using Json = nlohmann::ordered_json;

nlopt::algorithm AlgorithmNamed(const std::string& name) {
  if (name == "neldermead") return nlopt::LN_NELDERMEAD;
  if (name == "cobyla") return nlopt::LN_COBYLA;
  if (name == "direct") return nlopt::GN_DIRECT_L;
  if (name == "crs") return nlopt::GN_CRS2_LM;
  GE_DEMAND(name == "bobyqa");  // the space file allows no other
  return nlopt::LN_BOBYQA;
}

std::string Ended(nlopt::result r) {
  switch (r) {
    case nlopt::MAXEVAL_REACHED:
      return "the budget was spent";
    case nlopt::XTOL_REACHED:
      return "converged: the step fell below 0.1 % of every range";
    case nlopt::FTOL_REACHED:
    case nlopt::STOPVAL_REACHED:
    case nlopt::SUCCESS:
      return "converged";
    default:
      return "NLopt result " + std::to_string(static_cast<int>(r));
  }
}

// The index of `x` a constraint names.
std::optional<double> IndexNamed(const metrics::QualityIndices& x, const std::string& name) {
  for (const metrics::QualityIndexField& f : metrics::kQualityIndexFields) {
    if (name == f.name) return x.*f.member;
  }
  GE_DEMAND(false && "an index the space file allows");
  return std::nullopt;
}

// The mean of each index over the seeds where it is defined.
metrics::QualityIndices MeanIndices(const std::vector<metrics::QualityIndices>& seeds) {
  metrics::QualityIndices mean;
  for (const metrics::QualityIndexField& f : metrics::kQualityIndexFields) {
    double sum = 0;
    int n = 0;
    for (const metrics::QualityIndices& s : seeds) {
      if (s.*f.member) {
        sum += *(s.*f.member);
        ++n;
      }
    }
    if (n > 0) mean.*f.member = sum / n;
  }
  return mean;
}

// What makes two searches the same one (the budget aside: a rerun may spend more).
Json SearchIdentity(const TaskSpec& task, const GripperDesign& start, const DesignSpace& space,
                    std::uint64_t seed) {
  Json parameters = Json::array();
  for (const SpaceParameter& p : space.parameters) {
    parameters.push_back({{"name", p.name}, {"lower", p.lower}, {"upper", p.upper}});
  }
  Json constraints = Json::object();
  for (const IndexConstraint& k : space.constraints) constraints[k.index] = k.at_least;
  Json identity = {{"task", task.name},
                   {"start", start.name},
                   {"parameters", parameters},
                   {"constraints", constraints},
                   {"samples", task.sampling.n},
                   {"seeds", space.seeds},
                   {"algorithm", space.algorithm},
                   {"seed", seed}};
  Json compare = Json::array();
  for (const GripperDesign& g : space.compare) compare.push_back(g.name);
  identity["compare"] = compare;
  identity.update(ScoringSettingsJson(task));
  return identity;
}

// Records the search in a store that holds none, or checks that it holds this one.
void ClaimForSearch(store::Store* db, const Json& identity) {
  if (db->Meta("study"))
    ThrowInputError({db->path()}, "holds a study; give the search its own --out folder");
  const std::optional<std::string> held = db->Meta(std::string(kSearchKey));
  if (!held) {
    if (!db->Runs().empty()) ThrowInputError({db->path()}, "holds runs that belong to no search");
    db->SetMeta(kSearchKey, identity.dump());
    return;
  }
  if (Json::parse(*held) != identity) {
    ThrowInputError({db->path()},
                    "holds another search (other task, start, space or seed); give this one its "
                    "own --out folder");
  }
}

// One search: the NLopt callback's state.
class Search {
 public:
  Search(const TaskSpec& task, const GripperDesign& start, const DesignSpace& space,
         const OptimizeOptions& options, store::Store* store)
      : task_(task), start_(start), space_(space), options_(options), store_(store) {
    if (!store_) return;
    for (store::RunRecord& r : store_->Runs()) {
      const Json settings = Json::parse(r.info.settings_json);
      const auto it = settings.find("optimize");
      if (it == settings.end()) continue;
      stored_[{it->at("id").get<std::string>(), r.info.seed}] = std::move(r);
    }
  }

  // NLopt's objective over the box-normalised parameters u in [0, 1]^n.
  double Objective(const std::vector<double>& u) {
    Candidate c;
    c.index = static_cast<int>(result_.candidates.size());
    for (std::size_t i = 0; i < u.size(); ++i) {
      const SpaceParameter& p = space_.parameters[i];
      c.x.push_back(p.lower + std::clamp(u[i], 0.0, 1.0) * (p.upper - p.lower));
    }
    c.design = WithParameters(start_, space_, c.x);
    c.design.name = start_.name + "_opt" + std::to_string(c.index);
    c.problem = GripperDesignProblem(c.design);
    if (c.problem.empty()) Evaluate(&c);
    if (stopped_) return 0;
    Score(&c, /*jaw_only=*/!c.quality);  // without Q, a jaw constraint ruled it out unsimulated
    result_.candidates.push_back(c);
    if (c.Feasible() &&
        (!result_.best || c.objective > result_.candidates[*result_.best].objective)) {
      result_.best = c.index;
    }
    if (store_) store_->SetMeta(CandidateKey(c.index), CandidateJson(c).dump());
    if (options_.on_candidate) options_.on_candidate(c);
    return c.objective;
  }

  // Evaluates each of the space's compare grippers on the same seeds, into the result.
  void Compare() {
    for (const GripperDesign& g : space_.compare) {
      Compared c;
      c.name = g.name;
      std::tie(c.indices, c.quality) =
          EvaluateOnSeeds(g, {{"id", "compare " + g.name}}, &c.resumed);
      if (stopped_) return;
      if (store_) {
        store_->SetMeta(
            CompareKey(static_cast<int>(result_.compared.size())),
            Json{{"name", c.name}, {"indices", IndicesJson(c.indices, c.quality)}}.dump());
      }
      result_.compared.push_back(c);
    }
  }

  bool stopped() const { return stopped_; }
  OptimizeResult& result() { return result_; }

 private:
  // Simulates the candidate on every seed, unless a constraint on the jaw alone (stress,
  // volume) already rules it out.
  void Evaluate(Candidate* c) {
    const metrics::JawIndices jaw = metrics::JawIndicesOf(c->design);
    c->indices.stress = jaw.stress_index;
    c->indices.volume = jaw.volume_index;
    Score(c, true);
    if (!c->violated.empty()) return;
    const Json id = {{"id", "candidate " + std::to_string(c->index)}, {"x", c->x}};
    std::tie(c->indices, c->quality) = EvaluateOnSeeds(c->design, id, &c->resumed);
  }

  // The indices of `design` on every seed, their means, and the mean Q (an undefined one as
  // 0). `id` tells its runs from the others' in the store, and must match a stored run's.
  std::pair<metrics::QualityIndices, std::optional<double>> EvaluateOnSeeds(
      const GripperDesign& design, const Json& id, int* resumed) {
    std::vector<metrics::QualityIndices> seeds;
    double q_sum = 0;
    for (std::uint64_t seed : space_.seeds) {
      const auto [indices, quality] = EvaluateSeed(design, id, seed, resumed);
      if (stopped_) return {};
      seeds.push_back(indices);
      q_sum += quality.value_or(0);
    }
    return {MeanIndices(seeds), q_sum / static_cast<double>(space_.seeds.size())};
  }

  std::pair<metrics::QualityIndices, std::optional<double>> EvaluateSeed(
      const GripperDesign& design, const Json& id, std::uint64_t seed, int* resumed) {
    Json settings = {{"optimize", id}, {"task_file", task_.source}, {"seed", seed}};
    settings.update(GraspSettingsJson(task_));
    settings["simulation"] = SimulationJson(task_.simulation, EvaluationOptions().wrench);
    settings.update(ScoringSettingsJson(task_));
    std::optional<std::int64_t> run;
    if (store_) {
      const auto it = stored_.find({id.at("id").get<std::string>(), seed});
      if (it != stored_.end()) {
        const store::RunRecord& r = it->second;
        if (Json::parse(r.info.settings_json).at("optimize") != id) {
          ThrowInputError({store_->path()},
                          "run " + std::to_string(r.id) + " evaluated " +
                              id.at("id").get<std::string>() +
                              " otherwise: the store holds another search (other task, start, "
                              "space or build); give this one its own --out folder");
        }
        if (r.status == store::RunStatus::kComplete) {
          ++*resumed;
          return IndicesFromJson(Json::parse(r.summary_json).at("indices"));
        }
        run = r.id;
      } else {
        run = store_->BeginRun({"study", task_.name, design.name, seed, settings.dump()});
      }
    }
    EvaluationOptions eval;
    eval.seed = seed;
    eval.threads = options_.threads;
    eval.cache_dir = options_.cache_dir;
    eval.stop = options_.stop;
    const Evaluation e = pipeline::Evaluate(task_, design, eval, store_, run.value_or(0));
    if (!e.complete) {
      stopped_ = true;
      return {};
    }
    if (store_) store_->FinishRun(*run, RunSummaryJson(e).dump());
    return {IndicesOf(e), e.quality};
  }

  // The objective: Q when the design is valid and meets every constraint; else below 0,
  // the further the worse, so that the search is led back: -shortfall for missed
  // constraints (each at most 1), less than any of those for a design that cannot be built.
  // Before the simulation (`jaw_only`) only the constraints on the jaw itself are judged.
  void Score(Candidate* c, bool jaw_only) const {
    c->violated.clear();
    if (!c->problem.empty()) {
      c->objective = -1.0 - static_cast<double>(space_.constraints.size());
      return;
    }
    double shortfall = 0;
    for (const IndexConstraint& k : space_.constraints) {
      if (jaw_only && k.index != "stress" && k.index != "volume") continue;
      const double value = IndexNamed(c->indices, k.index).value_or(0);
      if (value >= k.at_least) continue;
      shortfall += k.at_least - value;
      char text[96];
      std::snprintf(text, sizeof text, "%s %.3f < %g", k.index.c_str(), value, k.at_least);
      c->violated.emplace_back(text);
    }
    c->objective = c->violated.empty() ? c->quality.value_or(0) : -shortfall;
  }

  const TaskSpec& task_;
  const GripperDesign& start_;
  const DesignSpace& space_;
  const OptimizeOptions& options_;
  store::Store* store_;
  std::map<std::pair<std::string, std::uint64_t>, store::RunRecord> stored_;  // by (id, seed)
  OptimizeResult result_;
  bool stopped_{false};
};

}  // namespace

std::string CandidateKey(int index) { return "optimize/candidate/" + std::to_string(index); }

std::string CompareKey(int index) { return "optimize/compare/" + std::to_string(index); }

nlohmann::ordered_json CandidateJson(const Candidate& c) {
  return {{"index", c.index},
          {"name", c.design.name},
          {"x", c.x},
          {"feasible", c.Feasible()},
          {"problem", c.problem},
          {"violated", c.violated},
          {"indices", IndicesJson(c.indices, c.quality)},
          {"objective", c.objective},
          {"resumed", c.resumed}};
}

OptimizeResult Optimize(const TaskSpec& given, const GripperDesign& start, const DesignSpace& space,
                        const OptimizeOptions& options, store::Store* store) {
  TaskSpec task = given;
  if (space.samples) task.sampling.n = *space.samples;
  if (space.objective) task.quality = *space.objective;
  if (store) ClaimForSearch(store, SearchIdentity(task, start, space, options.seed));
  Search search(task, start, space, options, store);

  const auto n = static_cast<unsigned>(space.parameters.size());
  nlopt::opt opt(AlgorithmNamed(space.algorithm), n);
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  opt.set_maxeval(space.budget);
  opt.set_xtol_abs(1e-3);
  std::exception_ptr error;
  struct Callback {
    Search* search;
    std::exception_ptr* error;
    nlopt::opt* opt;
  } callback{&search, &error, &opt};
  opt.set_max_objective(
      [](const std::vector<double>& u, std::vector<double>&, void* data) {
        auto* c = static_cast<Callback*>(data);
        try {
          const double f = c->search->Objective(u);
          if (c->search->stopped()) c->opt->force_stop();
          return f;
        } catch (...) {
          // NLopt would swallow it into a bare failure: kept, and rethrown below.
          *c->error = std::current_exception();
          c->opt->force_stop();
          return 0.0;
        }
      },
      &callback);
  // The start, clamped into the box; the local methods' first steps a quarter of each
  // range: Q is noisy at small steps (another design samples other grasps), and a small first
  // step keeps a local method near its start.
  std::vector<double> u;
  const std::vector<double> x0 = ParameterValues(start, space);
  for (std::size_t i = 0; i < n; ++i) {
    const SpaceParameter& p = space.parameters[i];
    u.push_back(std::clamp((x0[i] - p.lower) / (p.upper - p.lower), 0.0, 1.0));
  }
  opt.set_initial_step(std::vector<double>(n, 0.25));
  nlopt::srand(options.seed);  // CRS draws its population; the others draw nothing

  OptimizeResult& result = search.result();
  double f = 0;
  try {
    result.ended = Ended(opt.optimize(u, f));
    result.complete = true;
  } catch (const nlopt::forced_stop&) {
    if (error) std::rethrow_exception(error);
    result.ended = "stopped";
  } catch (const nlopt::roundoff_limited&) {
    result.ended = "converged as far as rounding allows";
    result.complete = true;
  }
  if (result.complete) {
    search.Compare();
    result.complete = !search.stopped();
  }
  if (store) {
    store->SetMeta(kSearchResultKey, Json{{"ended", result.ended},
                                          {"complete", result.complete},
                                          {"candidates", result.candidates.size()},
                                          {"best", result.best ? Json(*result.best) : Json()}}
                                         .dump());
  }
  return std::move(result);
}

}  // namespace ge::pipeline
