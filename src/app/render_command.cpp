// pancake render: PNG frames or a video from a finished run's snapshots.
#include <memory>
#include <string>

#include "app/commands.hpp"

namespace pancake::app {

namespace {
struct RenderOptions {
  std::string run_dir;
  std::string camera = "fig2";
  std::string frames_dir;
  std::string video;
  std::string size = "1280x720";
  int fps = 25;
  double from = 0.0;
  double to = -1.0;
};
}  // namespace

CommandAction add_render_command(CLI::App& cli) {
  auto opt = std::make_shared<RenderOptions>();
  auto* sub = cli.add_subcommand("render", "Render a run's snapshots to PNG frames or a video, without simulating");
  sub->add_option("OUT", opt->run_dir, "run folder written by 'pancake run'")->required();
  sub->add_option("--camera", opt->camera, "camera preset: fig2 or a [render.cameras.NAME] of the scene");
  sub->add_option("--frames", opt->frames_dir, "write one PNG per snapshot into this folder");
  sub->add_option("--video", opt->video, "write an H.264 MP4 video to this file");
  sub->add_option("--size", opt->size, "frame size WxH in pixels, both even");
  sub->add_option("--fps", opt->fps, "video frames per second");
  sub->add_option("--from", opt->from, "first simulated time to render, s");
  sub->add_option("--to", opt->to, "last simulated time to render, s (default: the end)");
  // the options must outlive parsing: the action owns them
  return [opt] { return not_available_yet("render", "the OpenGL renderer"); };
}

}  // namespace pancake::app
