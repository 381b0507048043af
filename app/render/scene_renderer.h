#pragma once
// Draws the scene of a trajectory, like the paper's figures, into an
// offscreen multisampled framebuffer with OpenGL 3.3 core: the payload in
// light blue, the robots as gray cubes with black arms reaching to their grip
// points, the payload centre of mass's path so far as a red dashed line, a
// grid on a floor below the run, and a drop line from the target to the
// floor with an axis triad at its foot. Text and the target marker are drawn later, on the
// read-back image (overlay.h).
//
// Needs a current OpenGL context (egl_context.h); reads only the
// trajectory.

#include <memory>
#include <optional>
#include <vector>

#include "app/render/camera.h"
#include "app/render/gl.h"
#include "app/render/scene_state.h"
#include "app/trajectory/trajectory.h"

namespace cot::render {

// Fixed decorations of a run, shared with the overlay (which labels them).
struct SceneLayout {
  double floor_height = 0.0;  // z of the grid plane
  double grid_spacing = 1.0;  // m
  Eigen::AlignedBox2d grid;   // extent of the grid in x and y
  Vec3 axes_origin = Vec3::Zero();
  double axes_length = 1.0;
};

SceneLayout scene_layout(const Trajectory& trajectory);

class SceneRenderer {
 public:
  // @throws std::runtime_error for an OpenGL failure, or `samples` above
  // what the driver offers.
  SceneRenderer(const Trajectory& trajectory, int width, int height, int samples);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // Draws one frame. Afterwards the finished, single-sampled image is bound
  // as GL_READ_FRAMEBUFFER, rows top to bottom in memory order (the image is
  // drawn upside down so that OpenGL's bottom-up rows come out top-down
  // without a flip per frame), RGBA.
  //
  // Through the same camera as the frame before, only the part of the frame
  // that can have changed is drawn and resolved (the team where it was and
  // where it is, and the path drawn since); the rest of the resolved image
  // is the previous frame's. Whatever draw() draws that moves must therefore
  // lie inside moving_extent().
  void draw(const SceneState& state, const Camera& camera);

  const SceneLayout& layout() const { return layout_; }
  // Pixels [x, x + width) × [y, y + height), rows counted from the top.
  struct PixelRect {
    int x = 0, y = 0, width = 0, height = 0;
    bool operator==(const PixelRect& o) const { return x == o.x && y == o.y && width == o.width && height == o.height; }
  };
  // The part of the frame that anything drawn can cover through `camera`
  // (the whole frame when some of the scene is behind the camera).
  PixelRect content_rect(const Camera& camera) const;
  // Points whose convex hull holds everything of `state` that moves from
  // frame to frame: the payload, the robots, their arms and grippers, and
  // the path from frame `path_from` of the trajectory on.
  std::vector<Vec3> moving_extent(const SceneState& state, std::size_t path_from) const;
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct Resources;
  const Trajectory& trajectory_;
  int width_, height_;
  SceneLayout layout_;
  std::vector<Vec3> extent_;         // points whose convex hull holds everything drawn
  Eigen::AlignedBox3d payload_box_;  // the payload's mesh, in its frame P
  PixelRect resolved_;               // content_rect of the last resolve, outside which the resolved image is background
  // The previous frame, to draw only what changed since: its camera, the
  // part of the image its moving parts covered, and its path length.
  struct Drawn {
    Eigen::Matrix4d view_projection = Eigen::Matrix4d::Zero();
    PixelRect moving;
    std::size_t path_frames = 0;
  };
  std::optional<Drawn> drawn_;
  std::unique_ptr<Resources> gl_;
};

}  // namespace cot::render
