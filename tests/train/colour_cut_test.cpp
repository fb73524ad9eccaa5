// `sixpack cut-colour` on smoke-sized models: a model whose col1 is dead is cut into a colour-free
// model that loads with exactly its tensors; a model that uses colour is refused, nothing written.
#include "train/colour_cut.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "models/sixpack_net.h"
#include "tests/testing/error_of.h"
#include "tests/testing/temp_dir.h"
#include "train/checkpoint.h"
#include "train/train_config.h"
#include "train/trainer.h"

namespace sixpack::train {
namespace {

namespace fs = std::filesystem;
using Net = models::SixPackNet<float>;

class ColourCutTest : public testing::TempDirTest {
 protected:
  // A model folder (config.yaml + weights.safetensors) of the smoke config's network, seed 3;
  // col1 dead (a large negative bias) if `dead_colour`.
  std::string write_model(const std::string& name, bool dead_colour) {
    const core::Config config = core::Config::load(train_schema(), "configs/smoke.yaml");
    Net net(net_config(config), 3);
    if (dead_colour) {
      autograd::Var<float> bias = net.parameters().get("fusion.col1.bias");
      bias.mutable_value().fill(-1e3F);
    }
    std::string folder = path(name);
    fs::create_directories(folder);
    save_weights(folder + "/weights.safetensors", RunState{.step = 20, .best_validation = 0.5},
                 net.parameters(), config);
    config.save(folder + "/config.yaml");
    return folder;
  }
};

TEST_F(ColourCutTest, DeadColourLayerIsCutIntoAColourFreeModel) {
  const std::string model = write_model("dead", true);
  const ColourCut cut = cut_colour(model, path("cut"), 3);
  EXPECT_EQ(cut.weights, model + "/weights.safetensors");
  EXPECT_EQ(cut.frames, 6);

  const core::Config config = load_run_config(path("cut"));
  EXPECT_FALSE(config.get_bool("model.colour"));
  Net colour_free(net_config(config), 0);  // every tensor present, nothing extra
  const auto metadata = load_weights(path("cut/weights.safetensors"), colour_free.parameters());
  EXPECT_EQ(metadata.at("step"), "20");
  EXPECT_EQ(
      colour_free.parameters().count() + 14,
      Net(net_config(load_run_config(model)), 0).parameters().count());  // 5 convs + project + col1

  EXPECT_NE(testing::error_of([&] {
              cut_colour(path("cut"), path("again"), 1);
            }).find("no colour path to cut"),
            std::string::npos);
}

TEST_F(ColourCutTest, ModelThatUsesColourIsRefusedAndNothingIsWritten) {
  const std::string model = write_model("alive", false);
  const std::string message = testing::error_of([&] { cut_colour(model, path("cut"), 2); });
  EXPECT_NE(message.find(model + "/weights.safetensors"), std::string::npos) << message;
  EXPECT_NE(message.find("uses colour"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(path("cut")));
}

}  // namespace
}  // namespace sixpack::train
