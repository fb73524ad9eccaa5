#include "data/frame_bank.h"

#include <fmt/format.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "core/errors.h"
#include "core/io.h"
#include "core/json.h"
#include "data/binary_io.h"
#include "data/categories.h"
#include "data/sampling_rng.h"
#include "data/surface_sampling.h"

namespace sixpack::data {

namespace fs = std::filesystem;

namespace {

constexpr char kViewMagic[8] = {'S', 'X', 'V', 'I', 'E', 'W', '1', '\0'};
constexpr char kInstanceMagic[8] = {'S', 'X', 'I', 'N', 'S', 'T', '1', '\0'};

std::string instance_dir(const std::string& dir, const std::string& name) {
  return (fs::path(dir) / "instances" / name).string();
}
std::string instance_path(const std::string& dir, const std::string& name) {
  return instance_dir(dir, name) + "/instance.bin";
}
std::string view_path(const std::string& dir, const std::string& name, int index) {
  return fmt::format("{}/view_{:04d}.bin", instance_dir(dir, name), index);
}
std::string meta_path(const std::string& dir) { return (fs::path(dir) / "bank.json").string(); }

nlohmann::json intrinsics_json(const core::Intrinsics& k) {
  return {{"fx", k.fx}, {"fy", k.fy},       {"cx", k.cx},
          {"cy", k.cy}, {"width", k.width}, {"height", k.height}};
}

core::Intrinsics intrinsics_from_json(const nlohmann::json& j) {
  core::Intrinsics k;
  k.fx = j.at("fx").get<double>();
  k.fy = j.at("fy").get<double>();
  k.cx = j.at("cx").get<double>();
  k.cy = j.at("cy").get<double>();
  k.width = j.at("width").get<int>();
  k.height = j.at("height").get<int>();
  return k;
}

nlohmann::json scene_json(const SceneSettings& s) {
  return {{"min_distance", s.min_distance},
          {"max_distance", s.max_distance},
          {"min_elevation", s.min_elevation},
          {"max_elevation", s.max_elevation},
          {"max_roll", s.max_roll},
          {"look_jitter", s.look_jitter},
          {"max_distractors", s.max_distractors},
          {"placement_radius", s.placement_radius},
          {"occluder_probability", s.occluder_probability},
          {"texture_size", s.texture_size}};
}

nlohmann::json depth_noise_json(const render::DepthNoiseOptions& o) {
  return {{"enabled", o.enabled},
          {"axial_base", o.axial_base},
          {"axial_quadratic", o.axial_quadratic},
          {"axial_offset", o.axial_offset},
          {"lateral_sigma_px", o.lateral_sigma_px},
          {"baseline", o.baseline},
          {"subpixel_steps", o.subpixel_steps},
          {"edge_threshold", o.edge_threshold},
          {"edge_dropout", o.edge_dropout},
          {"grazing_angle", o.grazing_angle},
          {"grazing_dropout", o.grazing_dropout},
          {"emitter_x", o.emitter_x},
          {"flying_pixel", o.flying_pixel},
          {"dark_dropout", o.dark_dropout},
          {"specular_dropout", o.specular_dropout},
          {"transparent_dropout", o.transparent_dropout},
          {"material_block_px", o.material_block_px},
          {"specular_outlier", o.specular_outlier},
          {"specular_outlier_range", o.specular_outlier_range},
          {"min_range", o.min_range},
          {"max_range", std::isfinite(o.max_range) ? o.max_range : -1.0},
          {"temporal_sigma", o.temporal_sigma},
          {"temporal_correlation", o.temporal_correlation},
          {"temporal_cell_px", o.temporal_cell_px}};
}

std::vector<uint8_t> encode_png(const cv::Mat& image, const std::string& what) {
  cv::Mat stored;  // a new buffer: the caller's image stays RGB
  if (image.channels() == 3) {
    cv::cvtColor(image, stored, cv::COLOR_RGB2BGR);
  } else {
    stored = image;
  }
  std::vector<uint8_t> bytes;
  core::check(cv::imencode(".png", stored, bytes, {cv::IMWRITE_PNG_COMPRESSION, 1}),
              "bank: cannot encode the {} as PNG", what);
  return bytes;
}

cv::Mat decode_png(const std::vector<uint8_t>& bytes, int type, const cv::Size& size,
                   const std::string& path, const char* what) {
  cv::Mat image;
  try {
    image = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    image = cv::Mat();
  }
  core::check(!image.empty(), "{}: the {} is not a readable PNG", path, what);
  core::check(image.type() == type && image.size() == size,
              "{}: the {} is {}x{} of type {}, the view's crop wants {}x{} of type {}", path, what,
              image.cols, image.rows, image.type(), size.width, size.height, type);
  if (type == CV_8UC3) cv::cvtColor(image, image, cv::COLOR_BGR2RGB);
  return image;
}

// Finite, orthonormal and right-handed, to a float's precision.
bool is_pose(const core::Pose& pose) {
  if (!pose.R.allFinite() || !pose.t.allFinite()) return false;
  const double orthogonality = (pose.R * pose.R.transpose() - Eigen::Matrix3d::Identity()).norm();
  return orthogonality < 1e-6 && pose.R.determinant() > 0;
}

cv::Mat millimetres(const cv::Mat& metres) {
  cv::Mat out(metres.size(), CV_16UC1);
  for (int v = 0; v < metres.rows; ++v) {
    const float* in = metres.ptr<float>(v);
    uint16_t* row = out.ptr<uint16_t>(v);
    for (int u = 0; u < metres.cols; ++u) {
      const double mm = std::isfinite(in[u]) && in[u] > 0 ? std::round(in[u] * 1000.0) : 0.0;
      row[u] = static_cast<uint16_t>(std::clamp(mm, 0.0, 65535.0));
    }
  }
  return out;
}

// Angle bounds of a circle of radius r centred at (x, z), z > r, seen from the origin: the pixel
// range f tan(atan2(x, z) +- asin(r / |(x, z)|)) + c of the planes through the camera tangent to
// a sphere.
std::pair<double, double> tangent_range(double x, double z, double r, double f, double c) {
  const double alpha = std::atan2(x, z);
  const double beta = std::asin(r / std::hypot(x, z));
  return {f * std::tan(alpha - beta) + c, f * std::tan(alpha + beta) + c};
}

// Mesh cache of one worker: the distractor pool, loaded when first drawn.
class DistractorPool {
 public:
  DistractorPool(const BankSettings& settings, render::Renderer& renderer) : renderer_(renderer) {
    const Category& target = category_by_id(settings.category_id);
    for (const Category& c : categories()) {
      if (c.id == target.id) continue;
      const auto train = source_instances(settings.instances, c, Split::kTrain);
      const auto n = std::min<size_t>(train.size(), std::max(settings.distractor_pool, 0));
      records_.insert(records_.end(), train.begin(), train.begin() + n);
    }
    meshes_.resize(records_.size());
  }
  ~DistractorPool() {
    for (const auto& mesh : meshes_)
      if (mesh) renderer_.forget(mesh.get());
  }
  DistractorPool(const DistractorPool&) = delete;
  DistractorPool& operator=(const DistractorPool&) = delete;

  std::vector<const core::Mesh*> all() {
    std::vector<const core::Mesh*> out;
    for (size_t i = 0; i < records_.size(); ++i) {
      if (!meshes_[i]) meshes_[i] = std::make_unique<core::Mesh>(load_instance(records_[i]));
      out.push_back(meshes_[i].get());
    }
    return out;
  }

 private:
  render::Renderer& renderer_;
  std::vector<InstanceRecord> records_;
  std::vector<std::unique_ptr<core::Mesh>> meshes_;
};

std::optional<BankView> attempt_view(const BankSettings& s, const core::Mesh& mesh,
                                     const std::vector<const core::Mesh*>& pool,
                                     render::Renderer& renderer, std::mt19937_64& rng) {
  std::vector<const core::Mesh*> distractors;
  const int n =
      pool.empty() ? 0 : std::uniform_int_distribution<int>(0, s.scene.max_distractors)(rng);
  distractors.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) distractors.push_back(pick(pool, rng));
  Layout layout = make_layout({&mesh}, distractors, s.scene, rng);
  const core::Pose world_from_object = layout.objects[0].world_from_object;
  const core::Pose camera = random_viewpoint(world_from_object.t, s.scene, rng);
  if (std::uniform_real_distribution<double>(0, 1)(rng) < s.scene.occluder_probability)
    add_occluder(layout, camera.inverse().t, world_from_object.t, rng);
  render::RenderedFrame frame = renderer.render(layout.view(camera));
  layout.release(renderer);

  BankView view;
  view.pose = camera * world_from_object;
  const Eigen::Vector3d extents = mesh.bounds().sizes().cast<double>();
  view.crop = bank_crop(s.intrinsics, view.pose, extents, s);
  if (view.crop.empty() || cv::countNonZero(frame.mask(view.crop) == 1) < s.min_pixels)
    return std::nullopt;  // hidden or out of view
  // Each view is frame 0 of its own stream of the sensor's temporal noise; the stream's seed is
  // drawn only when the sensor has that noise, so banks without it keep their random stream.
  const uint64_t stream = s.depth_noise.temporal_sigma > 0 ? rng() : 0;
  const render::SensorInput sensor{frame.depth, frame.material, 0, stream};
  const cv::Mat depth =
      render::add_depth_noise(sensor, s.intrinsics, s.depth_noise, rng(), view.crop);
  view.rgb = frame.rgb(view.crop).clone();
  view.depth = millimetres(depth(view.crop));
  view.mask = (frame.mask(view.crop) == 1) / 255;
  return view;
}

// Whether `path` holds a readable file of this kind (a torn or corrupt one is made again).
template <typename Read>
bool readable(const std::string& path, Read read) {
  if (!fs::is_regular_file(path)) return false;
  try {
    read(path);
    return true;
  } catch (const core::Error&) {
    return false;
  }
}

nlohmann::json bank_meta(const BankSettings& settings, const std::vector<InstanceRecord>& records) {
  nlohmann::json instances = nlohmann::json::array();
  for (const auto& r : records)
    instances.push_back({{"name", instance_name(r)}, {"split", split_name(r.split)}});
  return {{"format", kBankFormat},
          {"hash", bank_settings_hash(settings)},
          {"settings", bank_settings_json(settings)},
          {"instances", instances}};
}

// Writes bank.json for a new bank, or checks that the folder's bank has these settings.
void claim_folder(const std::string& dir, const nlohmann::json& meta) {
  const std::string path = meta_path(dir);
  if (!fs::exists(path)) {
    core::check(!fs::exists(dir) || fs::is_empty(dir),
                "{}: the folder is not empty and holds no bank.json; pick another --out", dir);
    core::write_text_atomic(path, meta.dump(2) + "\n");
    return;
  }
  const nlohmann::json old = core::read_json(path);
  core::check(old.is_object(), "{}: not a bank's bank.json (not a JSON object)", path);
  core::check(old.value("hash", "") == meta["hash"].get<std::string>(),
              "{}: the bank there was made with other settings (hash {}, these settings hash to "
              "{}); pick another --out",
              path, old.value("hash", "?"), meta["hash"].get<std::string>());
}

}  // namespace

nlohmann::json bank_settings_json(const BankSettings& s) {
  return {{"category", category_by_id(s.category_id).name},
          {"instances",
           {{"manifest", s.instances.manifest},
            {"master_seed", s.instances.master_seed},
            {"train", s.instances.counts.train},
            {"val", s.instances.counts.val}}},
          {"distractor_pool", s.distractor_pool},
          {"intrinsics", intrinsics_json(s.intrinsics)},
          {"scene", scene_json(s.scene)},
          {"depth_noise", depth_noise_json(s.depth_noise)},
          {"views", s.views},
          {"max_prior_jitter", s.max_prior_jitter},
          {"max_cube_factor", s.max_cube_factor},
          {"min_pixels", s.min_pixels},
          {"max_attempts", s.max_attempts},
          {"surface_samples", s.surface_samples},
          {"seed", s.seed}};
}

std::string bank_settings_hash(const BankSettings& settings) {
  return core::fnv1a_hex(bank_settings_json(settings).dump());
}

core::Intrinsics BankView::intrinsics(const core::Intrinsics& full) const {
  core::Intrinsics k = full;
  k.cx -= crop.x;
  k.cy -= crop.y;
  k.width = crop.width;
  k.height = crop.height;
  return k;
}

void write_view(const BankView& view, const std::string& path) {
  core::check(view.rgb.type() == CV_8UC3 && view.depth.type() == CV_16UC1 &&
                  view.mask.type() == CV_8UC1 && view.rgb.size() == view.crop.size() &&
                  view.depth.size() == view.crop.size() && view.mask.size() == view.crop.size(),
              "write_view {}: images must be RGB8, uint16 depth and uint8 mask of the crop's size",
              path);
  Writer w;
  for (char c : kViewMagic) w.put(c);
  for (int value : {view.crop.x, view.crop.y, view.crop.width, view.crop.height})
    w.put<int32_t>(value);
  w.put_pose(view.pose);
  for (const auto& [image, what] :
       {std::pair{view.rgb, "colour"}, {view.depth, "depth"}, {view.mask, "mask"}}) {
    const std::vector<uint8_t> png = encode_png(image, what);
    w.put_array(png.data(), png.size());
  }
  core::write_bytes_atomic(path, w.bytes);
}

namespace {

// Magic, crop and pose: what precedes the images.
constexpr size_t kViewHeaderBytes = sizeof(kViewMagic) + 4 * sizeof(int32_t) + 12 * sizeof(double);

void read_view_header(Reader& r, const std::string& path, BankView& view) {
  r.expect_magic(kViewMagic, "sixpack bank view");
  view.crop.x = r.get<int32_t>();
  view.crop.y = r.get<int32_t>();
  view.crop.width = r.get<int32_t>();
  view.crop.height = r.get<int32_t>();
  core::check(view.crop.x >= 0 && view.crop.y >= 0 && view.crop.width > 0 && view.crop.height > 0 &&
                  view.crop.width <= 16384 && view.crop.height <= 16384,
              "{}: bad crop {}x{} at ({}, {})", path, view.crop.width, view.crop.height,
              view.crop.x, view.crop.y);
  view.pose = r.get_pose();
  core::check(is_pose(view.pose), "{}: the pose is not a finite rigid motion", path);
}

}  // namespace

core::Pose read_view_pose(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  core::check(in.good(), "{}: cannot open", path);
  std::vector<uint8_t> header(kViewHeaderBytes);
  in.read(reinterpret_cast<char*>(header.data()), static_cast<std::streamsize>(header.size()));
  header.resize(static_cast<size_t>(in.gcount()));
  Reader r(std::move(header), path);
  BankView view;
  read_view_header(r, path, view);
  return view.pose;
}

BankView read_view(const std::string& path) {
  Reader r(core::read_bytes(path), path);
  BankView view;
  read_view_header(r, path, view);
  const cv::Size size = view.crop.size();
  view.rgb = decode_png(r.get_array<uint8_t>(), CV_8UC3, size, path, "colour");
  view.depth = decode_png(r.get_array<uint8_t>(), CV_16UC1, size, path, "depth");
  view.mask = decode_png(r.get_array<uint8_t>(), CV_8UC1, size, path, "mask");
  r.expect_end();
  double highest = 0;
  cv::minMaxLoc(view.mask, nullptr, &highest);
  core::check(highest <= 1, "{}: mask values must be 0 or 1, found {}", path, highest);
  return view;
}

void write_bank_instance(const BankInstance& instance, const std::string& path) {
  Writer w;
  for (char c : kInstanceMagic) w.put(c);
  w.put_string(instance.name);
  w.put<uint8_t>(static_cast<uint8_t>(instance.split));
  for (int i = 0; i < 3; ++i) w.put(instance.extents(i));
  w.put_array(instance.surface.data(), instance.surface.size());
  core::write_bytes_atomic(path, w.bytes);
}

BankInstance read_bank_instance(const std::string& path) {
  Reader r(core::read_bytes(path), path);
  r.expect_magic(kInstanceMagic, "sixpack bank instance");
  BankInstance instance;
  instance.name = r.get_string();
  const auto split = r.get<uint8_t>();
  core::check(split <= static_cast<uint8_t>(Split::kTest), "{}: bad split {}", path, split);
  instance.split = static_cast<Split>(split);
  for (int i = 0; i < 3; ++i) instance.extents(i) = r.get<double>();
  core::check(instance.extents.allFinite() && instance.extents.minCoeff() > 0,
              "{}: extents must be finite and positive", path);
  instance.surface = r.get_array<Eigen::Vector3f>();
  core::check(!instance.surface.empty(), "{}: no surface samples", path);
  for (const auto& p : instance.surface)
    core::check(p.allFinite(), "{}: a surface sample is not finite", path);
  r.expect_end();
  return instance;
}

cv::Rect bank_crop(const core::Intrinsics& k, const core::Pose& pose,
                   const Eigen::Vector3d& extents, const BankSettings& settings) {
  const double cube_half = 0.5 * settings.max_cube_factor * extents.maxCoeff();
  const double radius = std::sqrt(3.0) * (cube_half + settings.max_prior_jitter);
  const Eigen::Vector3d& c = pose.t;
  const cv::Rect image(0, 0, k.width, k.height);
  if (c.z() - radius < 1e-3) return image;  // the sphere reaches the camera: all of the image
  const auto [u0, u1] = tangent_range(c.x(), c.z(), radius, k.fx, k.cx);
  const auto [v0, v1] = tangent_range(c.y(), c.z(), radius, k.fy, k.cy);
  // The same rounding as the search crop's (data/frame_preparation), so its crop lies inside.
  const int left = static_cast<int>(std::clamp(std::floor(u0), 0.0, double(k.width)));
  const int top = static_cast<int>(std::clamp(std::floor(v0), 0.0, double(k.height)));
  const int right = static_cast<int>(std::clamp(std::ceil(u1) + 1, 0.0, double(k.width)));
  const int bottom = static_cast<int>(std::clamp(std::ceil(v1) + 1, 0.0, double(k.height)));
  if (right <= left || bottom <= top) return {};
  return {left, top, right - left, bottom - top};
}

BankView render_view(const BankSettings& settings, const InstanceRecord& record,
                     const core::Mesh& mesh, const std::vector<const core::Mesh*>& distractors,
                     int index, render::Renderer& renderer) {
  const uint64_t stream = settings.seed ^ (record.seed * 0x9E3779B97F4A7C15ull);
  for (int a = 0; a < settings.max_attempts; ++a) {
    std::mt19937_64 rng = indexed_rng(stream, index, a);
    if (auto view = attempt_view(settings, mesh, distractors, renderer, rng)) return *view;
  }
  core::fail("bank: view {} of {}: no usable viewpoint in {} attempts", index,
             instance_name(record), settings.max_attempts);
}

void make_bank(const BankSettings& settings, const std::string& dir, int workers,
               const Progress& progress) {
  core::check(settings.views >= 2, "bank: views per instance must be >= 2, got {}", settings.views);
  core::check(workers >= 1, "bank: workers must be >= 1, got {}", workers);
  const Category& category = category_by_id(settings.category_id);
  std::vector<InstanceRecord> records =
      source_instances(settings.instances, category, Split::kTrain);
  const auto val = source_instances(settings.instances, category, Split::kVal);
  records.insert(records.end(), val.begin(), val.end());
  claim_folder(dir, bank_meta(settings, records));

  std::atomic<size_t> next{0};
  std::atomic<int64_t> done{0};
  const int64_t total = static_cast<int64_t>(records.size()) * settings.views;
  std::mutex report;
  std::exception_ptr error;
  std::atomic<bool> failed{false};
  const auto work = [&] {
    try {
      render::Renderer renderer(settings.intrinsics);
      DistractorPool pool(settings, renderer);
      for (size_t i = next++; i < records.size() && !failed; i = next++) {
        const InstanceRecord& record = records[i];
        const std::string name = instance_name(record);
        std::unique_ptr<core::Mesh> mesh;
        const auto loaded = [&]() -> const core::Mesh& {
          if (!mesh) mesh = std::make_unique<core::Mesh>(load_instance(record));
          return *mesh;
        };
        if (!readable(instance_path(dir, name), read_bank_instance)) {
          const core::Mesh& m = loaded();
          write_bank_instance({name, record.split, m.bounds().sizes().cast<double>(),
                               sample_surface(m, settings.surface_samples, record.seed)},
                              instance_path(dir, name));
        }
        for (int v = 0; v < settings.views; ++v) {
          const std::string path = view_path(dir, name, v);
          if (!readable(path, read_view))
            write_view(render_view(settings, record, loaded(), pool.all(), v, renderer), path);
          std::lock_guard lock(report);
          if (progress) progress(++done, total);
        }
        if (mesh) renderer.forget(mesh.get());
      }
    } catch (...) {
      std::lock_guard lock(report);
      if (!error) error = std::current_exception();
      failed = true;
    }
  };
  std::vector<std::thread> threads;
  threads.reserve(static_cast<size_t>(workers));
  for (int w = 0; w < workers; ++w) threads.emplace_back(work);
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
}

FrameBank::FrameBank(const std::string& dir) : dir_(dir) {
  const std::string path = meta_path(dir);
  core::check(fs::is_regular_file(path),
              "{}: no frame bank here (bank.json missing); make one "
              "with `sixpack data bank CONFIG --out {}`",
              dir, dir);
  std::vector<std::pair<std::string, std::string>> listed;
  try {
    const nlohmann::json meta = core::read_json(path);
    core::check(meta.at("format").get<std::string>() == kBankFormat,
                "{}: unknown format '{}' (this build reads {})", path,
                meta.at("format").get<std::string>(), kBankFormat);
    settings_ = meta.at("settings");
    hash_ = meta.at("hash").get<std::string>();
    category_ = settings_.at("category").get<std::string>();
    intrinsics_ = intrinsics_from_json(settings_.at("intrinsics"));
    views_ = settings_.at("views").get<int>();
    max_prior_jitter_ = settings_.at("max_prior_jitter").get<double>();
    max_cube_factor_ = settings_.at("max_cube_factor").get<double>();
    for (const auto& entry : meta.at("instances"))
      listed.emplace_back(entry.at("name").get<std::string>(),
                          entry.at("split").get<std::string>());
  } catch (const nlohmann::json::exception& e) {
    core::fail("{}: {}", path, e.what());
  }
  category_by_name(category_);  // an unknown category is an Error
  core::check(views_ >= 2 && !listed.empty(), "{}: a bank needs >= 2 views of >= 1 instance", path);
  for (const auto& [name, split] : listed) {
    BankInstance instance = read_bank_instance(instance_path(dir, name));
    core::check(instance.name == name && split_name(instance.split) == split,
                "{}: holds {} ({}), bank.json lists {} ({})", instance_path(dir, name),
                instance.name, split_name(instance.split), name, split);
    for (int v = 0; v < views_; ++v)
      core::check(fs::is_regular_file(view_path(dir, name, v)),
                  "{}: missing; the bank is incomplete: run `sixpack data bank` with its config "
                  "again to complete it",
                  view_path(dir, name, v));
    instances_.push_back(std::move(instance));
  }
}

core::Pose FrameBank::view_pose(int instance, int index) const {
  core::check(instance >= 0 && instance < static_cast<int>(instances_.size()) && index >= 0 &&
                  index < views_,
              "{}: no view {} of instance {}", dir_, index, instance);
  return read_view_pose(view_path(dir_, instances_[static_cast<size_t>(instance)].name, index));
}

std::vector<int> FrameBank::instances_of(Split split) const {
  std::vector<int> out;
  for (size_t i = 0; i < instances_.size(); ++i)
    if (instances_[i].split == split) out.push_back(static_cast<int>(i));
  return out;
}

BankView FrameBank::view(int instance, int index) const {
  core::check(instance >= 0 && instance < static_cast<int>(instances_.size()) && index >= 0 &&
                  index < views_,
              "{}: no view {} of instance {}", dir_, index, instance);
  const std::string path = view_path(dir_, instances_[static_cast<size_t>(instance)].name, index);
  BankView view = read_view(path);
  core::check((view.crop & cv::Rect(0, 0, intrinsics_.width, intrinsics_.height)) == view.crop,
              "{}: the crop lies outside the bank's {}x{} image", path, intrinsics_.width,
              intrinsics_.height);
  return view;
}

BankPairs::BankPairs(const FrameBank& bank, const BankPairSettings& settings)
    : bank_(bank), settings_(settings), instances_(bank.instances_of(settings.split)) {
  core::check(!instances_.empty(), "{}: the bank holds no {} instances", bank.dir(),
              split_name(settings.split));
  core::check(settings.prior_jitter <= bank.max_prior_jitter() + 1e-12,
              "{}: the bank's crops allow a prior jitter up to {} m, the config asks for {} m; "
              "make a bank with a wider margin",
              bank.dir(), bank.max_prior_jitter(), settings.prior_jitter);
  core::check(settings.frame.cube_factor <= bank.max_cube_factor() + 1e-12,
              "{}: the bank's crops allow a cube factor up to {}, the config asks for {}; make a "
              "bank with a wider margin",
              bank.dir(), bank.max_cube_factor(), settings.frame.cube_factor);
  if (settings.max_view_change < std::numbers::pi) partners_ = view_partners();
}

std::vector<std::vector<std::vector<int>>> BankPairs::view_partners() const {
  std::vector<std::vector<std::vector<int>>> partners(bank_.instances().size());
  const double min_cosine = std::cos(settings_.max_view_change);
  for (int i : instances_) {
    std::vector<Eigen::Vector3d> sight(static_cast<size_t>(bank_.views()));
    for (int v = 0; v < bank_.views(); ++v) {
      const core::Pose pose = bank_.view_pose(i, v);
      sight[static_cast<size_t>(v)] = (-pose.R.transpose() * pose.t).normalized();
    }
    auto& of_instance = partners[static_cast<size_t>(i)];
    of_instance.resize(sight.size());
    for (size_t a = 0; a < sight.size(); ++a) {
      size_t nearest = a == 0 ? 1 : 0;
      for (size_t b = 0; b < sight.size(); ++b) {
        if (b == a) continue;
        const double cosine = sight[a].dot(sight[b]);
        if (cosine >= min_cosine) of_instance[a].push_back(static_cast<int>(b));
        if (cosine > sight[a].dot(sight[nearest])) nearest = b;
      }
      if (of_instance[a].empty()) of_instance[a].push_back(static_cast<int>(nearest));
    }
  }
  return partners;
}

int BankPairs::second_view(int instance, int first, std::mt19937_64& rng) const {
  if (!partners_.empty())
    return pick(partners_[static_cast<size_t>(instance)][static_cast<size_t>(first)], rng);
  const int v = std::uniform_int_distribution<int>(0, bank_.views() - 2)(rng);
  return v >= first ? v + 1 : v;
}

void swap_background(BankView& view, const BankView& source) {
  cv::Mat rgb, depth, source_mask;
  cv::resize(source.rgb, rgb, view.crop.size(), 0, 0, cv::INTER_LINEAR);
  cv::resize(source.depth, depth, view.crop.size(), 0, 0, cv::INTER_NEAREST);
  cv::resize(source.mask, source_mask, view.crop.size(), 0, 0, cv::INTER_NEAREST);
  const cv::Mat object = (view.mask == 1) & (view.depth > 0);
  // The source's own instance sits at its crop's centre, so pasted it would be a second instance
  // of the category on top of this one: only the source's background is taken.
  const cv::Mat replaced = (view.mask == 0) & (source_mask == 0);
  const cv::Mat readings = replaced & (depth > 0);
  if (cv::countNonZero(object) == 0 || cv::countNonZero(readings) == 0) return;
  const double shift = cv::mean(view.depth, object)[0] - cv::mean(depth, readings)[0];
  cv::Mat shifted;
  depth.convertTo(shifted, CV_32FC1);
  shifted += shift;
  shifted.setTo(1, shifted < 1);  // still a reading, however far the shift
  shifted.setTo(0, depth == 0);   // holes stay holes
  shifted.convertTo(depth, CV_16UC1);
  rgb.copyTo(view.rgb, replaced);
  depth.copyTo(view.depth, replaced);
}

std::optional<core::PreparedFrame> BankPairs::prepare(BankView view, const BankInstance& instance,
                                                      std::mt19937_64& rng) const {
  core::Pose prior = view.pose;
  prior.R = prior.R * core::Pose::from_euler(uniform_vector(settings_.prior_rotation, rng), {}).R;
  prior.t += uniform_vector(settings_.prior_jitter, rng);
  // Drawn only when asked for, so banks trained without the swap keep their random stream.
  if (settings_.background_swap > 0 &&
      std::uniform_real_distribution<double>(0, 1)(rng) < settings_.background_swap)
    swap_background(view, bank_.view(pick(instances_, rng), std::uniform_int_distribution<int>(
                                                                0, bank_.views() - 1)(rng)));
  jitter_colours(view.rgb, settings_.colour, rng);
  cv::Mat depth;
  view.depth.convertTo(depth, CV_32FC1, 0.001);
  return prepare_frame(view.rgb, depth, view.intrinsics(bank_.intrinsics()), prior,
                       instance.extents, settings_.frame, rng);
}

core::TrainingPair BankPairs::make(uint64_t seed, int64_t index) const {
  const Category& category = category_by_name(bank_.category());
  for (int a = 0; a < settings_.max_attempts; ++a) {
    std::mt19937_64 rng = indexed_rng(seed, index, a);
    const int which = pick(instances_, rng);
    const BankInstance& instance = bank_.instances()[static_cast<size_t>(which)];
    const int v0 = std::uniform_int_distribution<int>(0, bank_.views() - 1)(rng);
    const int v1 = second_view(which, v0, rng);
    core::TrainingPair pair;
    pair.category = category.index();
    pair.symmetric = category.symmetric;
    pair.extents = instance.extents;
    pair.surface_samples = instance.surface;
    bool complete = true;
    for (int k = 0; k < 2 && complete; ++k) {
      BankView view = bank_.view(which, k == 0 ? v0 : v1);
      pair.gt_pose[k] = view.pose;
      auto frame = prepare(std::move(view), instance, rng);
      complete = frame.has_value();
      if (complete) pair.frames[k] = std::move(*frame);
    }
    if (complete) return pair;
  }
  core::fail("{}: pair {} of seed {}: no usable pair of views in {} attempts", bank_.dir(), index,
             seed, settings_.max_attempts);
}

}  // namespace sixpack::data
