// ldy-train: the training commands of ldy (train, anchors, export), the only
// ones that link libtorch. ldy hands them over here (tools/main.cpp), so that
// every other command starts without loading libtorch.
#include <CLI/CLI.hpp>

#include "tools/train_command.h"
#include "tools/training_commands.h"

int main(int argc, char** argv) {
  CLI::App app{"ldy: synthetic drone-landing data and the lightDenseYOLO marker tracker (training commands)"};
  app.name("ldy");  // usage lines read as the command the user typed
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("ldy ") + LDY_VERSION);

  ldy::training::TrainOptions train;
  auto add_data_options = [&](CLI::App* cmd) {
    cmd->add_option("--data", train.data_dir, "VOC-layout dataset (ldy generate's, or any with class 'marker')")
        ->required()
        ->check(CLI::ExistingDirectory);
    cmd->add_option("--split", train.train_split, "Training split list (ImageSets/Main/NAME.txt)")->capture_default_str();
    cmd->add_option("--curriculum", train.curriculum,
                    "Phases SIZES@SHARE[/FRAME_SHARE] separated by ';' (docs/training.md)")
        ->capture_default_str();
    cmd->add_option("--images", train.images, "Training images over the whole run")->capture_default_str();
    cmd->add_option("--batch", train.batch, "Images per step")->capture_default_str();
    cmd->add_option("--seed", train.seed, "Seed of the weights and of every sample")->capture_default_str();
  };
  CLI::App* train_cmd = app.add_subcommand("train", ldy::tools::training_command_description("train"));
  add_data_options(train_cmd);
  train_cmd->add_option("--out", train.out_dir, "Run folder: checkpoint.pt, state.json, log.jsonl")->required();
  train_cmd->add_option("--val-split", train.val_split, "Validation split list")->capture_default_str();
  train_cmd->add_flag("--resume", train.resume, "Continue the run in --out (same options)");
  train_cmd->add_option("--init-from", train.init_from,
                        "Start from this run's weights, network and anchors (fine-tuning)")
      ->check(CLI::ExistingDirectory);
  train_cmd->add_option("--frame-share", train.sampler.frame_share, "Share of full-frame windows")
      ->capture_default_str();
  train_cmd->add_option("--zoom-share", train.sampler.zoom_share, "Share of zoom windows around the marker")
      ->capture_default_str();
  train_cmd->add_option("--native-share", train.sampler.native_share,
                        "Share of the tracker's crops around the marker, max(96, 3 x marker) px")
      ->capture_default_str();
  train_cmd->add_option("--hard-negative-share", train.sampler.hard_negative_share,
                        "Share of the same crops around ring proposals that are not the marker")
      ->capture_default_str();
  train_cmd->add_option("--hard-negatives", train.hard_negatives_per_image, "Ring proposals kept per image")
      ->capture_default_str();
  train_cmd->add_option("--time-budget", train.time_budget_s, "Stop with a checkpoint after this many seconds (0: none)")
      ->capture_default_str();
  train_cmd->add_option("--max-steps", train.max_steps, "Stop with a checkpoint after this many steps (0: none)")
      ->capture_default_str();
  train_cmd->add_option("--checkpoint-interval", train.checkpoint_interval_s, "Seconds between checkpoints")
      ->capture_default_str();
  train_cmd->add_option("--threads", train.threads, "libtorch threads (results are bit-identical per count)")
      ->capture_default_str();
  train_cmd->add_option("--epoch-images", train.epoch_images, "Images between validations")->capture_default_str();
  train_cmd->add_option("--lr", train.learning_rate, "Base learning rate (Table 6: 0.0001)")->capture_default_str();
  train_cmd->add_option("--momentum", train.momentum, "SGD momentum")->capture_default_str();
  train_cmd->add_option("--decay", train.weight_decay, "Weight decay")->capture_default_str();
  train_cmd->add_option("--burn-in", train.burn_in_steps, "Steps of Darknet burn-in")->capture_default_str();
  train_cmd->add_option("--objectness", train.objectness, "Objectness loss: mse (Darknet, the paper) or bce")
      ->capture_default_str()
      ->check(CLI::IsMember({"mse", "bce"}));
  train_cmd->add_option("--anchors", train.anchors, "kmeans (on the training boxes) or yolov2 (the paper's priors)")
      ->capture_default_str()
      ->check(CLI::IsMember({"kmeans", "yolov2"}));
  train_cmd->add_flag("--gray", train.network.gray_input, "Gray input: the mean of R, G and B (section 4.1)");
  train_cmd->add_option("--growth", train.network.growth, "Dense growth rate (Table 3: 32)")->capture_default_str();
  train_cmd->add_option("--block1-layers", train.network.block1_layers, "Layers of dense block 1 (6)")
      ->capture_default_str();
  train_cmd->add_option("--block2-layers", train.network.block2_layers, "Layers of dense block 2 (12)")
      ->capture_default_str();
  train_cmd->add_option("--stem-channels", train.network.stem_channels, "Stem convolution width (64)")
      ->capture_default_str();
  train_cmd->add_option("--bottleneck-width", train.network.bottleneck_width, "Bottleneck 1x1 width (128)")
      ->capture_default_str();
  train_cmd->add_option("--transition-channels", train.network.transition1_channels, "Transition 1 width (128)")
      ->capture_default_str();
  train_cmd->add_option("--transition2-channels", train.network.transition2_channels, "Transition 2 width (256)")
      ->capture_default_str();
  train_cmd->add_option("--lateral-channels", train.network.lateral_channels, "Lateral bottleneck width (32)")
      ->capture_default_str();
  train_cmd->add_option("--head-channels", train.network.head_channels, "Inner head width (320)")
      ->capture_default_str();
  train_cmd->add_option("--val-images", train.val_images, "Validation images per epoch")->capture_default_str();
  train_cmd->add_option("--val-size", train.val_size, "Full-frame validation input size")->capture_default_str();
  train_cmd->add_option("--val-crop-size", train.val_crop_size, "Crop validation input size")->capture_default_str();
  train_cmd->add_flag("--quiet", train.quiet, "No progress lines");

  int anchor_samples = 4000;
  CLI::App* anchors_cmd = app.add_subcommand("anchors", ldy::tools::training_command_description("anchors"));
  add_data_options(anchors_cmd);
  anchors_cmd->add_option("--samples", anchor_samples, "Training samples whose boxes are clustered")
      ->capture_default_str();

  ldy::training::ExportOptions export_options;
  CLI::App* export_cmd = app.add_subcommand("export", ldy::tools::training_command_description("export"));
  export_cmd->add_option("--run", export_options.run_dir, "Run folder of ldy train")
      ->required()
      ->check(CLI::ExistingDirectory);
  export_cmd->add_option("--out", export_options.out_path, "ONNX file to write")->required();
  export_cmd->add_option("--opset", export_options.opset, "ONNX opset")
      ->capture_default_str()
      ->check(CLI::Range(11, 13));
  export_cmd->add_option("--input-size", export_options.input_size, "Declared input size (multiple of 32)")
      ->capture_default_str();

  CLI11_PARSE(app, argc, argv);

  if (train_cmd->parsed()) return ldy::tools::run_train_command(train);
  if (anchors_cmd->parsed()) return ldy::tools::run_anchors_command(train, anchor_samples);
  if (export_cmd->parsed()) return ldy::tools::run_export_command(export_options);
  return 0;
}
