#include "train/trainer.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>
#include <variant>

#include "autograd/ops.h"
#include "autograd/optimizers.h"
#include "autograd/product_threads.h"
#include "core/errors.h"
#include "core/io.h"
#include "core/progress.h"
#include "core/run_dir.h"
#include "core/svg_plot.h"
#include "data/categories.h"
#include "data/pair_queue.h"
#include "losses/pair_loss.h"
#include "models/sixpack_net.h"
#include "train/checkpoint.h"
#include "train/train_config.h"

namespace sixpack::train {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using Net = models::SixPackNet<float>;
using Terms = losses::LossTerms<float>;

namespace {

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The two optimisers behind one interface.
class Optimizer {
 public:
  Optimizer(const core::Config& c, const std::vector<autograd::Var<float>>& params)
      : impl_(make(c, params)) {}
  void step() {
    std::visit([](auto& o) { o.step(); }, impl_);
  }
  float lr() const {
    return std::visit([](const auto& o) { return o.lr(); }, impl_);
  }
  void set_lr(double lr) {
    std::visit([lr](auto& o) { o.set_lr(static_cast<float>(lr)); }, impl_);
  }
  std::map<std::string, core::Tensor<float>> state(const std::vector<std::string>& names) const {
    return std::visit([&](const auto& o) { return o.state(names); }, impl_);
  }
  void load_state(const std::map<std::string, core::Tensor<float>>& state,
                  const std::vector<std::string>& names) {
    std::visit([&](auto& o) { o.load_state(state, names); }, impl_);
  }

 private:
  using Impl = std::variant<autograd::Adam<float>, autograd::Sgd<float>>;
  static Impl make(const core::Config& c, const std::vector<autograd::Var<float>>& params) {
    const auto lr = static_cast<float>(c.get_double("optim.lr"));
    const auto wd = static_cast<float>(c.get_double("optim.weight_decay"));
    if (c.get_string("optim.name") == "adam") {
      return autograd::Adam<float>(params, {lr, 0.9f, 0.999f, 1e-8f, wd});
    }
    const auto momentum = static_cast<float>(c.get_double("optim.momentum"));
    return autograd::Sgd<float>(params, {lr, momentum, wd});
  }
  Impl impl_;
};

losses::LossConfig loss_config(const core::Config& c) {
  losses::LossConfig l;
  l.weights.anchor = c.get_double("loss.anc");
  l.weights.mvc = c.get_double("loss.mvc");
  l.weights.centroid = c.get_double("loss.cen");
  l.weights.rotation = c.get_double("loss.rot");
  l.weights.silhouette = c.get_double("loss.sil");
  l.weights.separation = c.get_double("loss.sep");
  l.weights.translation = c.get_double("loss.tra");
  l.cube_units = c.get_string("loss.units") == "cube";
  l.theta_scale = c.get_double("loss.theta_scale");
  return l;
}

Terms pair_terms(const Net& net, const core::TrainingPair& pair, const losses::LossConfig& lc) {
  std::array<losses::FramePrediction<float>, 2> predictions;
  for (int f = 0; f < 2; ++f) {
    const auto out = net.forward(pair.frames[f]);
    predictions[f] = {out.confidence, out.keypoints};
  }
  return losses::pair_losses(predictions, pair, lc);
}

// Loss terms in logging order.
const std::vector<std::pair<const char*, autograd::Var<float> Terms::*>>& term_fields() {
  static const std::vector<std::pair<const char*, autograd::Var<float> Terms::*>> kFields = {
      {"anchor", &Terms::anchor},           {"mvc", &Terms::mvc},
      {"translation", &Terms::translation}, {"rotation", &Terms::rotation},
      {"separation", &Terms::separation},   {"silhouette", &Terms::silhouette},
      {"centroid", &Terms::centroid},       {"total", &Terms::total}};
  return kFields;
}

// Running means of the loss terms over a logging window.
struct Window {
  std::map<std::string, double> sums;
  int64_t pairs = 0;
  double grad_norm_sum = 0;
  int64_t steps = 0;

  void add(const Terms& t) {
    for (const auto& [name, field] : term_fields()) sums[name] += (t.*field).value()[0];
    ++pairs;
  }
  double mean(const std::string& name) const {
    const auto it = sums.find(name);
    return pairs > 0 && it != sums.end() ? it->second / static_cast<double>(pairs) : 0.0;
  }
};

// Names the first non-finite loss term, or returns empty.
std::string non_finite_term(const Terms& t) {
  for (const auto& [name, field] : term_fields()) {
    if (!std::isfinite((t.*field).value()[0])) return name;
  }
  return {};
}

// A line of metrics.jsonl as the trainer writes it (an object with an integer "step"), or null:
// a torn last line after kill -9, or anything else in its place.
nlohmann::json metrics_line(const std::string& line) {
  const auto j = nlohmann::json::parse(line, nullptr, false);
  const bool ours = j.is_object() && j.contains("step") && j["step"].is_number_integer();
  return ours ? j : nlohmann::json();
}

void truncate_metrics(const std::string& path, int64_t last_step) {
  if (!fs::exists(path)) return;
  std::istringstream in(core::read_text(path));
  std::string kept, line;
  while (std::getline(in, line)) {
    const nlohmann::json j = metrics_line(line);
    if (!j.is_null() && j["step"].get<int64_t>() <= last_step) kept += line + "\n";
  }
  core::write_text_atomic(path, kept);
}

void write_loss_plot(const std::string& run_dir) {
  std::istringstream in(core::read_text(run_dir + "/metrics.jsonl"));
  core::PlotSeries train{"train total", {}, {}}, val{"validation score", {}, {}};
  std::string line;
  while (std::getline(in, line)) {
    const nlohmann::json j = metrics_line(line);
    for (auto [series, key] : {std::pair{&train, "total"}, std::pair{&val, "val_score"}}) {
      if (j.is_null() || !j.contains(key) || !j[key].is_number()) continue;
      series->x.push_back(j["step"].get<double>());
      series->y.push_back(j[key].get<double>());
    }
  }
  core::PlotOptions options;
  options.title = "training loss";
  options.x_label = "step";
  options.y_label = "loss (log)";
  options.log_y = true;
  core::write_text_atomic(run_dir + "/loss.svg", core::line_plot_svg({train, val}, options));
}

// model.init's weights into `net`. A colour-free run may start from a model with colour: the file
// is checked against the network with colour, and its colour path (RGB encoder, col1) left out.
void load_init(const core::Config& config, Net& net) {
  const std::string path = config.get_string("model.init");
  models::NetConfig with_colour = net_config(config);
  if (with_colour.colour || !has_parameter(path, "fusion.col1.weight")) {
    load_weights(path, net.parameters());
    return;
  }
  with_colour.colour = true;
  Net full(with_colour, 0);
  load_weights(path, full.parameters());
  net.parameters().assign(full.parameters().values(), path);  // all but the colour path
}

// The network copies a step's pairs are split over (optim.replicas): pair i of the step runs on
// copy i % R, each copy on its own thread with its own tape, and the copies' gradients are summed
// into the trained network in copy order. The sum's order depends on R alone, never on the
// threads' timing, so a run is as deterministic with R copies as with one; R = 1 is the plain
// loop.
class StepReplicas {
 public:
  StepReplicas(const models::NetConfig& config, int count, uint64_t seed) {
    for (int r = 1; r < count; ++r) copies_.push_back(std::make_unique<Net>(config, seed));
  }

  struct Result {
    std::vector<Terms> terms;  // per pair, in pair order
    int64_t bad_pair = -1;     // the first pair with a non-finite term (its backward not run)
    std::string bad_term;
  };

  // Forward, losses and backward (of total * scale) of every pair into net's gradients.
  Result run(Net& net, const std::vector<core::TrainingPair>& pairs, const losses::LossConfig& lc,
             float scale) {
    const size_t count = copies_.size() + 1;
    Result result;
    result.terms.resize(pairs.size());
    std::vector<std::string> bad(pairs.size());
    const auto work = [&](size_t r) {
      Net& copy = r == 0 ? net : *copies_[r - 1];
      if (r > 0) copy_values(net, copy);
      for (size_t i = r; i < pairs.size(); i += count) {
        result.terms[i] = pair_terms(copy, pairs[i], lc);
        bad[i] = non_finite_term(result.terms[i]);
        if (!bad[i].empty()) {
          autograd::clear_tape<float>();
          return;
        }
        autograd::backward(autograd::scale(result.terms[i].total, scale));
      }
    };
    if (count == 1) {
      work(0);
    } else {
      run_on_threads(count, work);
      add_gradients(net);
    }
    for (size_t i = 0; i < pairs.size(); ++i) {
      if (bad[i].empty()) continue;
      result.bad_pair = static_cast<int64_t>(i);
      result.bad_term = bad[i];
      break;
    }
    return result;
  }

 private:
  // Copy r on thread r (copy 0 on the calling one), each with its products on one core.
  static void run_on_threads(size_t count, const std::function<void(size_t)>& work) {
    std::vector<std::exception_ptr> errors(count);
    const auto guarded = [&](size_t r) {
      try {
        autograd::ProductThreadsScope one_core(1);
        work(r);
      } catch (...) {
        errors[r] = std::current_exception();
      }
    };
    std::vector<std::thread> threads;
    for (size_t r = 1; r < count; ++r) threads.emplace_back(guarded, r);
    guarded(0);
    for (auto& t : threads) t.join();
    for (const auto& e : errors)
      if (e) std::rethrow_exception(e);
  }

  static void copy_values(const Net& from, Net& to) {
    const auto source = from.parameters().all();
    auto target = to.parameters().all();
    for (size_t j = 0; j < source.size(); ++j) {
      target[j].mutable_value() = source[j].value();
      target[j].zero_grad();
    }
  }

  void add_gradients(Net& net) {
    auto sum = net.parameters().all();
    for (const auto& copy : copies_) {
      const auto add = copy->parameters().all();
      for (size_t j = 0; j < sum.size(); ++j)
        sum[j].mutable_grad().array() += add[j].grad().array();
    }
  }

  std::vector<std::unique_ptr<Net>> copies_;
};

// Resume replays the log windows exactly only if a checkpoint never splits one.
void validate_schedule(const core::Config& c) {
  const int64_t log_every = c.get_int("schedule.log_every");
  const int64_t ckpt_every = c.get_int("schedule.checkpoint_every");
  core::check(
      ckpt_every % log_every == 0,
      "config: schedule.checkpoint_every ({}) must be a multiple of schedule.log_every ({})",
      ckpt_every, log_every);
}

struct ValidationScore {
  double score = 0;  // the released code's: 4 anchor + 3 mvc + centroid + 0.2 rotation
  std::map<std::string, double> terms;
};

ValidationScore validate(const Net& net, const std::vector<core::TrainingPair>& pairs,
                         const losses::LossConfig& lc) {
  autograd::NoGradGuard no_grad;
  Window window;
  ValidationScore result;
  for (const auto& pair : pairs) {
    const Terms terms = pair_terms(net, pair, lc);
    window.add(terms);
    result.score += terms.validation;
  }
  result.score /= static_cast<double>(std::max<size_t>(pairs.size(), 1));
  for (const auto& [name, field] : term_fields()) result.terms[name] = window.mean(name);
  return result;
}

// The frame bank of data.bank, opened and checked against the config (category, resolution, the
// pairs' margins); null without one.
std::shared_ptr<const data::FrameBank> open_bank(const core::Config& c) {
  const std::string dir = c.get_string("data.bank");
  if (dir.empty()) return nullptr;
  auto bank = std::make_shared<const data::FrameBank>(dir);
  check_bank_fits(*bank, c);
  for (const char* split : {"train", "val"}) data::BankPairs(*bank, bank_pair_settings(c, split));
  return bank;
}

// Pairs [first, first + count) of `seed` from `split`'s instances: formed from the bank's views
// when there is one (on data.workers light threads), else rendered live.
std::unique_ptr<data::PairQueue> make_queue(const core::Config& c,
                                            const std::shared_ptr<const data::FrameBank>& bank,
                                            const std::string& split, uint64_t seed, int64_t first,
                                            int64_t count, int workers) {
  const int capacity = static_cast<int>(c.get_int("data.queue"));
  if (!bank)
    return std::make_unique<data::PairQueue>(pair_config(c, split), seed, first, count, workers,
                                             capacity);
  auto pairs = std::make_shared<const data::BankPairs>(*bank, bank_pair_settings(c, split));
  return std::make_unique<data::PairQueue>(
      [bank, pairs, seed]() -> data::PairMaker {
        return [bank, pairs, seed](int64_t index) { return pairs->make(seed, index); };
      },
      first, count, workers, capacity);
}

// Training pairs in index order: from a frame bank, rendered on the fly by the worker pool, or
// read from a folder written by `sixpack data make` (the same pairs for the same seed; cycled
// when the run needs more than it holds).
class PairSource {
 public:
  PairSource(const core::Config& c, const std::shared_ptr<const data::FrameBank>& bank,
             int64_t first, int64_t count)
      : next_(first), frame_(frame_settings(c)), category_(c.get_string("data.category")) {
    dir_ = c.get_string("data.dataset");
    if (!dir_.empty()) {
      core::check(!bank, "config: data.dataset and data.bank are both set; choose one");
      reader_.emplace(dir_);
      core::check(reader_->size() > 0, "{}: the dataset holds no pairs", dir_);
      return;
    }
    queue_ = make_queue(c, bank, "train", static_cast<uint64_t>(c.get_int("seed")), first, count,
                        static_cast<int>(c.get_int("data.workers")));
  }
  core::TrainingPair next() {
    const int64_t index = next_++;
    if (reader_) {
      const int64_t stored = index % reader_->size();
      return checked(reader_->read(stored), stored);
    }
    auto pair = queue_->next();
    core::check(pair.has_value(), "train: the pair queue ended early at pair {}", index);
    return std::move(*pair);
  }

 private:
  // A folder of another category or made with other frame settings would train silently on the
  // wrong input.
  core::TrainingPair checked(core::TrainingPair pair, int64_t index) const {
    const std::string& shown = data::categories()[static_cast<size_t>(pair.category)].name;
    core::check(shown == category_,
                "{}: pair {} shows a {}, but the config trains data.category {}; make the "
                "dataset with this config",
                dir_, index, shown, category_);
    const int64_t grid = frame_.anchor_grid;
    for (const core::PreparedFrame& f : pair.frames) {
      core::check(f.anchors.size(0) == grid * grid * grid &&
                      f.points.size(0) == frame_.num_points && f.rgb.size(1) == frame_.crop_size,
                  "{}: pair {} has {} anchors, {} points and a {}-pixel crop, but the config "
                  "wants {}, {} and {} (frame.anchor_grid, frame.num_points, frame.crop_size); "
                  "make the dataset with this config",
                  dir_, index, f.anchors.size(0), f.points.size(0), f.rgb.size(1),
                  grid * grid * grid, frame_.num_points, frame_.crop_size);
    }
    return pair;
  }

  int64_t next_;
  data::FrameSettings frame_;
  std::string category_;
  std::string dir_;
  std::unique_ptr<data::PairQueue> queue_;
  std::optional<data::DatasetReader> reader_;
};

// A fresh run needs a folder without one: neither a run to resume, nor one that stopped before
// its first checkpoint, whose metrics.jsonl a new run would append to.
void check_fresh(const std::string& run_dir) {
  core::check(!fs::exists(run_dir + "/latest"),
              "{}: a run already exists here; resume it with --resume {} or pick another "
              "run.name",
              run_dir, run_dir);
  core::check(!fs::exists(run_dir + "/config.yaml"),
              "{}: a run was started here but stopped before its first checkpoint, so it cannot "
              "be resumed; remove the folder to start it again, or pick another run.name",
              run_dir);
}

}  // namespace

void check_resumable(const std::string& run_dir) {
  core::check(fs::is_directory(run_dir), "{}: no run to resume (not a folder)", run_dir);
  core::check(fs::exists(run_dir + "/config.yaml"), "{}: no run to resume (no config.yaml in it)",
              run_dir);
  core::check(fs::exists(run_dir + "/latest"),
              "{}: the run stopped before its first checkpoint (no {}/latest), so there is "
              "nothing to resume; remove the folder and start it again",
              run_dir, run_dir);
}

std::vector<core::TrainingPair> validation_pairs(const core::Config& c) {
  return validation_pairs(c, open_bank(c));
}

std::vector<core::TrainingPair> validation_pairs(
    const core::Config& c, const std::shared_ptr<const data::FrameBank>& bank) {
  const int64_t count = c.get_int("schedule.val_pairs");
  const int64_t val_seed = c.get_int("schedule.val_seed");
  const int64_t seed = val_seed > 0 ? val_seed : c.get_int("seed");
  const auto queue = make_queue(c, bank, "val", static_cast<uint64_t>(seed), 0, count,
                                std::max<int>(1, static_cast<int>(c.get_int("data.workers"))));
  std::vector<core::TrainingPair> pairs;
  while (auto pair = queue->next()) pairs.push_back(std::move(*pair));
  return pairs;
}

core::Config load_run_config(const std::string& run_dir) {
  return core::Config::load(train_schema(), run_dir + "/config.yaml");
}

TrainResult train(const core::Config& config, const TrainOptions& options) {
  const auto wall_start = Clock::now();
  const bool resuming = !options.resume_dir.empty();
  const std::string run_dir = resuming
                                  ? options.resume_dir
                                  : core::run_directory(config.get_string("run.root"),
                                                        config.get_string("run.name"), "run.name");
  validate_schedule(config);
  const auto check_folder = [&] { resuming ? check_resumable(run_dir) : check_fresh(run_dir); };
  check_folder();                       // before the lock file: a refused run gains none
  const auto bank = open_bank(config);  // before the run folder: a bad bank leaves nothing
  // Everything below up to the first write can fail; the folder is left as it was if it does.
  core::RunFolder folder(run_dir);
  check_folder();  // again, now that no other process can change it

  const auto seed = static_cast<uint64_t>(config.get_int("seed"));
  Net net(net_config(config), seed);
  const auto params = net.parameters().all();
  const auto& names = net.parameters().names();
  Optimizer optimizer(config, params);
  RunState state;
  const std::string checkpoint = resuming ? latest_checkpoint(run_dir) : "";
  if (resuming) {
    state = load_checkpoint(checkpoint, config, net.parameters(),
                            [&](const auto& s) { optimizer.load_state(s, names); });
  } else if (!config.get_string("model.init").empty()) {
    load_init(config, net);  // fresh optimiser state
  }

  const int64_t total_steps = config.get_int("schedule.steps");
  const int64_t accumulate = config.get_int("optim.accumulate");
  const int64_t log_every = config.get_int("schedule.log_every");
  const int64_t val_every = config.get_int("schedule.val_every");
  const int64_t ckpt_every = config.get_int("schedule.checkpoint_every");
  const auto clip = static_cast<float>(config.get_double("optim.clip_norm"));
  const losses::LossConfig lc = loss_config(config);
  StepReplicas replicas(net_config(config), static_cast<int>(config.get_int("optim.replicas")),
                        seed);

  core::check(state.step <= total_steps,
              "{}: the checkpoint is at step {}, past schedule.steps ({}) of its own config",
              checkpoint, state.step, total_steps);

  const std::vector<core::TrainingPair> val_pairs = validation_pairs(config, bank);
  PairSource pairs(config, bank, state.step * accumulate, (total_steps - state.step) * accumulate);

  // The first writes: all checks have passed.
  folder.keep();
  core::remove_stale_temps(run_dir);
  if (resuming) {
    truncate_metrics(run_dir + "/metrics.jsonl", state.step);
  } else {
    fs::create_directories(run_dir + "/checkpoints");
    config.save(run_dir + "/config.yaml");
  }
  std::ofstream metrics(run_dir + "/metrics.jsonl", std::ios::app);
  core::check(metrics.good(), "{}/metrics.jsonl: cannot open for appending", run_dir);
  core::Progress progress("step", options.quiet, state.step);
  TrainResult result;
  result.run_dir = run_dir;
  Window window;
  double data_wait = 0;
  const int64_t first_step = state.step;
  auto window_start = Clock::now();
  bool first_window = true;

  while (state.step < total_steps &&
         (options.stop_after == 0 || state.step - first_step < options.stop_after)) {
    net.parameters().zero_grad();
    std::vector<core::TrainingPair> step_pairs;
    const auto wait_start = Clock::now();
    for (int64_t i = 0; i < accumulate; ++i) step_pairs.push_back(pairs.next());
    data_wait += seconds_since(wait_start);
    const StepReplicas::Result step =
        replicas.run(net, step_pairs, lc, 1.0f / static_cast<float>(accumulate));
    if (step.bad_pair >= 0) {
      save_diagnostic(run_dir, state, net.parameters(), config);
      core::fail(
          "train: loss term '{}' is not finite at step {} (pair {}); diagnostic "
          "checkpoint saved in {}/checkpoints",
          step.bad_term, state.step, state.step * accumulate + step.bad_pair, run_dir);
    }
    for (const Terms& terms : step.terms) window.add(terms);
    const float grad_norm = autograd::clip_grad_norm(params, clip > 0 ? clip : INFINITY);
    if (!std::isfinite(grad_norm)) {
      save_diagnostic(run_dir, state, net.parameters(), config);
      core::fail(
          "train: gradient norm is not finite at step {}; diagnostic checkpoint saved in "
          "{}/checkpoints",
          state.step, run_dir);
    }
    optimizer.set_lr(scheduled_lr(config, state.step, total_steps));
    optimizer.step();
    ++state.step;
    window.grad_norm_sum += grad_norm;
    ++window.steps;

    const bool log_now = state.step % log_every == 0 || state.step == total_steps;
    const double window_seconds = seconds_since(window_start);
    const double pairs_per_second =
        window_seconds > 0 ? static_cast<double>(window.pairs) / window_seconds : 0.0;
    if (log_now) {
      nlohmann::json line = {{"step", state.step}};
      for (const auto& [name, field] : term_fields()) line[name] = window.mean(name);
      line["lr"] = optimizer.lr();
      line["grad_norm"] = window.grad_norm_sum / static_cast<double>(window.steps);
      line["pairs_per_s"] = pairs_per_second;
      line["wall_s"] = seconds_since(wall_start);
      metrics << line.dump() << "\n" << std::flush;
      if (first_window) result.first_loss = window.mean("total");
      first_window = false;
      result.last_loss = window.mean("total");
      window = Window();
      window_start = Clock::now();
    }
    progress.update(state.step, total_steps,
                    fmt::format("{:.1f} pairs/s  loss {:.4f}", pairs_per_second, result.last_loss),
                    log_now);

    if (state.step % val_every == 0 || state.step == total_steps) {
      const ValidationScore score = validate(net, val_pairs, lc);
      const bool best = score.score < state.best_validation;
      if (best) state.best_validation = score.score;
      nlohmann::json line = {{"step", state.step}, {"val_score", score.score}, {"best", best}};
      for (const auto& [name, value] : score.terms) line["val_" + name] = value;
      metrics << line.dump() << "\n" << std::flush;
      if (best) save_weights(run_dir + "/best.safetensors", state, net.parameters(), config);
    }
    if (state.step % ckpt_every == 0 || state.step == total_steps) {
      save_checkpoint(run_dir, state, net.parameters(), optimizer.state(names), config);
      write_loss_plot(run_dir);
    }
  }
  result.steps = state.step;
  result.best_validation = state.best_validation;
  result.seconds = seconds_since(wall_start);
  const double trained_pairs = static_cast<double>((state.step - first_step) * accumulate);
  result.pairs_per_second = result.seconds > 0 ? trained_pairs / result.seconds : 0.0;
  result.data_wait_fraction = result.seconds > 0 ? data_wait / result.seconds : 0.0;
  return result;
}

}  // namespace sixpack::train
