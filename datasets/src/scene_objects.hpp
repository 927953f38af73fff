#pragma once
// The toys of the demo scenes: their geometry, shading and shadows.

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace cgpip::detail {

enum class Shape { cup, block, pen, marble };

// Sizes in pixels. base_y is the image row of the object's nearest point: objects are drawn far (small base_y)
// to near, so a nearer object occludes a farther one.
struct SceneObject {
  Shape shape = Shape::block;
  cv::Vec3d colour;     // BGR in full light
  bool target = false;  // part of the mask
  double x = 0;         // horizontal centre
  double base_y = 0;
  double width = 0;     // cup body and block front: width; pen: length; marble: diameter
  double height = 0;    // cup body and block front: height; pen: thickness
  double depth = 0;     // block: visible depth of the top face, as a fraction of its width
  double angle = 0;     // pen: direction in radians; block: > 0 shows the right side, < 0 the left
  int handle_side = 1;  // cup: -1 handle on the left, +1 on the right
};

// The pixel rectangle the object covers (a pixel of margin included), for placement without overlaps.
cv::Rect object_bounds(const SceneObject& object);

// light_x: horizontal direction towards the light, -1 (left) .. 1 (right); the light is also above the camera.
// Paints the object over image (CV_32FC3) and writes id into ids (CV_8UC1) wherever it is visible. Pixels
// outside the image are clipped.
void draw_object(const SceneObject& object, double light_x, cv::Mat& image, cv::Mat& ids, std::uint8_t id);

// Darkens the footprint of the object in shade (CV_32FC1, 1 = unshadowed), away from the light.
void draw_shadow(const SceneObject& object, double light_x, cv::Mat& shade);

}  // namespace cgpip::detail
