#include "scene_objects.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace cgpip::detail {
namespace {

constexpr double kPi = 3.141592653589793;
constexpr int kShift = 4;       // fixed-point bits for fillPoly: sub-pixel outlines keep small toys round
constexpr double kView = 0.32;  // vertical squash of circles on the table: the camera looks slightly down

using Outline = std::vector<cv::Point2d>;
struct Part {
  int label;  // 0 erases what earlier parts drew
  Outline outline;
};

Outline ellipse_outline(cv::Point2d centre, double ax, double ay, double from_deg, double to_deg, int steps = 48) {
  Outline points;
  for (int i = 0; i <= steps; ++i) {
    const double a = (from_deg + (to_deg - from_deg) * i / steps) * kPi / 180.0;
    points.emplace_back(centre.x + ax * std::cos(a), centre.y + ay * std::sin(a));
  }
  return points;
}

struct Cup {
  double rx_top, ry_top, rx_bottom, ry_bottom, top_y, bottom_y, rim_x, rim_y;
  cv::Point2d handle;
  double handle_ax, handle_ay, handle_thickness;
};

Cup cup_geometry(const SceneObject& o) {
  Cup c{};
  c.rx_top = o.width / 2;
  c.ry_top = c.rx_top * kView;
  c.rx_bottom = 0.84 * c.rx_top;
  c.ry_bottom = c.rx_bottom * kView;
  c.bottom_y = o.base_y - c.ry_bottom;
  c.top_y = c.bottom_y - o.height;
  c.rim_x = std::max(1.5, 0.08 * c.rx_top);
  c.rim_y = c.rim_x * 0.6;
  c.handle = {o.x + o.handle_side * 0.9 * c.rx_top, c.top_y + 0.45 * o.height};
  c.handle_ax = 0.24 * o.width;
  c.handle_ay = 0.30 * o.height;
  c.handle_thickness = std::max(3.0, 0.12 * o.width);
  return c;
}

std::vector<Part> cup_parts(const SceneObject& o) {
  const Cup c = cup_geometry(o);
  const double inner_x = c.handle_ax - c.handle_thickness, inner_y = c.handle_ay - c.handle_thickness;
  Outline body{{o.x + c.rx_top, c.top_y}};
  const Outline bottom = ellipse_outline({o.x, c.bottom_y}, c.rx_bottom, c.ry_bottom, 0, 180);
  body.insert(body.end(), bottom.begin(), bottom.end());
  body.emplace_back(o.x - c.rx_top, c.top_y);
  return {{1, ellipse_outline(c.handle, c.handle_ax, c.handle_ay, 0, 360)},
          {0, ellipse_outline(c.handle, std::max(inner_x, 1.0), std::max(inner_y, 1.0), 0, 360)},
          {2, body},
          {3, ellipse_outline({o.x, c.top_y}, c.rx_top, c.ry_top, 0, 360)},
          {4, ellipse_outline({o.x, c.top_y}, c.rx_top - c.rim_x, c.ry_top - c.rim_y, 0, 360)}};
}

struct Block {
  double left, right, top, bottom, depth, side;
};

Block block_geometry(const SceneObject& o) {
  const double side = (o.angle >= 0 ? 1 : -1) * 0.22 * o.width;
  return {o.x - o.width / 2, o.x + o.width / 2, o.base_y - o.height, o.base_y, o.depth * o.width * 0.9, side};
}

std::vector<Part> block_parts(const SceneObject& o) {
  const Block b = block_geometry(o);
  const double edge = b.side > 0 ? b.right : b.left;
  return {
      {1, {{b.left, b.top}, {b.right, b.top}, {b.right, b.bottom}, {b.left, b.bottom}}},
      {2, {{b.left, b.top}, {b.right, b.top}, {b.right + b.side, b.top - b.depth}, {b.left + b.side, b.top - b.depth}}},
      {3, {{edge, b.bottom}, {edge, b.top}, {edge + b.side, b.top - b.depth}, {edge + b.side, b.bottom - b.depth}}}};
}

struct Pen {
  cv::Point2d centre, along, across;
  double half_length, half_thickness;
};

Pen pen_geometry(const SceneObject& o) {
  const cv::Point2d along(std::cos(o.angle), std::sin(o.angle) * kView * 2.2);
  const double norm = std::hypot(along.x, along.y);
  const cv::Point2d dir = along / norm;
  const double half_length = o.width / 2, half_thickness = o.height / 2;
  const double lowest = std::abs(dir.y) * half_length + half_thickness;
  return {{o.x, o.base_y - lowest}, dir, {-dir.y, dir.x}, half_length, half_thickness};
}

Outline pen_segment(const Pen& p, double from, double to, double width_from, double width_to) {
  const cv::Point2d a = p.centre + p.along * from, b = p.centre + p.along * to;
  return {a + p.across * width_from, b + p.across * width_to, b - p.across * width_to, a - p.across * width_from};
}

std::vector<Part> pen_parts(const SceneObject& o) {
  const Pen p = pen_geometry(o);
  const double l = p.half_length, t = p.half_thickness;
  return {{1, pen_segment(p, -l, 0.76 * l, t, t)},
          {2, pen_segment(p, -l, -0.62 * l, t * 1.15, t * 1.15)},
          {3, pen_segment(p, 0.76 * l, l, t, 0.25 * t)}};
}

std::vector<Part> marble_parts(const SceneObject& o) {
  const double r = o.width / 2;
  return {{1, ellipse_outline({o.x, o.base_y - r}, r, r, 0, 360, 32)}};
}

std::vector<Part> parts_of(const SceneObject& o) {
  switch (o.shape) {
    case Shape::cup:
      return cup_parts(o);
    case Shape::block:
      return block_parts(o);
    case Shape::pen:
      return pen_parts(o);
    case Shape::marble:
      return marble_parts(o);
  }
  return {};
}

cv::Rect bounds_of(const std::vector<Part>& parts) {
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (const Part& part : parts) {
    for (const cv::Point2d& p : part.outline) {
      x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
    }
  }
  const int left = int(std::floor(x0)) - 1, top = int(std::floor(y0)) - 1;
  return {left, top, int(std::ceil(x1)) + 2 - left, int(std::ceil(y1)) + 2 - top};
}

void fill(cv::Mat& target, const Outline& outline, cv::Point origin, const cv::Scalar& value) {
  std::vector<cv::Point> points;
  for (const cv::Point2d& p : outline) {
    points.emplace_back(int(std::lround((p.x - origin.x) * (1 << kShift))),
                        int(std::lround((p.y - origin.y) * (1 << kShift))));
  }
  const cv::Point* data = points.data();
  const int count = int(points.size());
  cv::fillPoly(target, &data, &count, 1, value, cv::LINE_8, kShift);
}

cv::Vec3d lit(const cv::Vec3d& colour, double shade, double specular) {
  const cv::Vec3d base = colour * shade;
  return base + (cv::Vec3d(255, 255, 255) - base) * std::clamp(specular, 0.0, 1.0);
}

// A vertical cylinder seen from the front: u = -1..1 across it.
double cylinder_diffuse(double u, double light_x) {
  const double normal = std::asin(std::clamp(u, -1.0, 1.0));
  return std::max(0.0, std::cos(normal - std::asin(light_x * 0.9)));
}

cv::Vec3d shade_cup(const SceneObject& o, int label, double px, double py, double light_x) {
  const Cup c = cup_geometry(o);
  if (label == 1) {  // handle: a bent tube, lit on the side facing the light
    const double u = (px - c.handle.x) / c.handle_ax;
    return lit(o.colour, 0.62 + 0.3 * std::max(0.0, u * light_x) + 0.1 * (py < c.handle.y), 0);
  }
  if (label == 3) return lit(o.colour, 1.02, 0.08);  // the rim catches the light from above
  if (label == 4) {  // inside: the far wall is lit, the near wall and the bottom are in shadow
    const double v = (py - (c.top_y - c.ry_top)) / (2 * c.ry_top);
    const double u = (px - o.x) / c.rx_top;
    return lit(o.colour, (0.78 - 0.42 * v) * (1.0 - 0.22 * u * light_x), 0);
  }
  const double t = std::clamp((py - c.top_y) / (c.bottom_y - c.top_y), 0.0, 1.0);
  const double radius = c.rx_top + (c.rx_bottom - c.rx_top) * t;
  const double u = (px - o.x) / radius;
  const double shade = (0.5 + 0.55 * cylinder_diffuse(u, light_x)) * (1.0 - 0.12 * t);
  const double highlight = std::sin(std::asin(light_x * 0.9) / 2);
  const double specular = 0.3 * std::exp(-std::pow((u - highlight) / 0.11, 2.0));
  return lit(o.colour, shade, specular);
}

cv::Vec3d shade_block(const SceneObject& o, int label, double py) {
  const Block b = block_geometry(o);
  if (label == 2) return lit(o.colour, 1.0, 0.04);
  if (label == 1) return lit(o.colour, 0.8 - 0.08 * (py - b.top) / std::max(1.0, b.bottom - b.top), 0);
  return lit(o.colour, 0.6, 0);
}

cv::Vec3d shade_pen(const SceneObject& o, int label, double px, double py, double light_x) {
  const Pen p = pen_geometry(o);
  const cv::Point2d d(px - p.centre.x, py - p.centre.y);
  const double v = std::clamp(d.dot(p.across) / p.half_thickness, -1.0, 1.0);
  const double shade = 0.55 + 0.5 * std::max(0.0, 1.0 - std::abs(v + 0.4 * light_x));
  if (label == 2) return lit(cv::Vec3d(40, 40, 40), shade, 0);     // black cap
  if (label == 3) return lit(cv::Vec3d(150, 190, 215), shade, 0);  // sharpened wood
  return lit(o.colour, shade, 0.2 * std::max(0.0, 1.0 - 4.0 * std::abs(v + 0.3)));
}

cv::Vec3d shade_marble(const SceneObject& o, double px, double py, double light_x) {
  const double r = o.width / 2;
  const double nx = (px - o.x) / r, ny = (py - (o.base_y - r)) / r;
  const double nz = std::sqrt(std::max(0.0, 1.0 - nx * nx - ny * ny));
  const cv::Vec3d light = cv::normalize(cv::Vec3d(light_x, -0.6, 0.8));
  const double diffuse = std::max(0.0, nx * light[0] + ny * light[1] + nz * light[2]);
  const cv::Vec3d half = cv::normalize(light + cv::Vec3d(0, 0, 1));
  const double specular = 0.7 * std::pow(std::max(0.0, nx * half[0] + ny * half[1] + nz * half[2]), 24.0);
  return lit(o.colour, 0.4 + 0.7 * diffuse, specular);
}

cv::Vec3d shade(const SceneObject& o, int label, double px, double py, double light_x) {
  switch (o.shape) {
    case Shape::cup:
      return shade_cup(o, label, px, py, light_x);
    case Shape::block:
      return shade_block(o, label, py);
    case Shape::pen:
      return shade_pen(o, label, px, py, light_x);
    case Shape::marble:
      return shade_marble(o, px, py, light_x);
  }
  return o.colour;
}

Outline shadow_outline(const SceneObject& o, double light_x) {
  const double away = -light_x * 0.3 * o.width;
  switch (o.shape) {
    case Shape::cup: {
      const Cup c = cup_geometry(o);
      return ellipse_outline({o.x + away, c.bottom_y}, c.rx_bottom * 1.3, c.ry_bottom * 1.7, 0, 360);
    }
    case Shape::block: {
      const Block b = block_geometry(o);
      return ellipse_outline({o.x + b.side / 2 + away, b.bottom - b.depth / 2}, o.width * 0.68, b.depth * 0.75 + 2, 0,
                             360);
    }
    case Shape::pen: {
      const Pen p = pen_geometry(o);
      return pen_segment(p, -p.half_length, p.half_length, p.half_thickness * 1.6, p.half_thickness * 1.6);
    }
    case Shape::marble:
      return ellipse_outline({o.x + away * 0.5, o.base_y - o.width * 0.1}, o.width * 0.55, o.width * 0.25, 0, 360);
  }
  return {};
}

}  // namespace

cv::Rect object_bounds(const SceneObject& object) { return bounds_of(parts_of(object)); }

void draw_object(const SceneObject& object, double light_x, cv::Mat& image, cv::Mat& ids, std::uint8_t id) {
  const std::vector<Part> parts = parts_of(object);
  const cv::Rect roi = bounds_of(parts) & cv::Rect(0, 0, image.cols, image.rows);
  if (roi.empty()) return;
  cv::Mat labels = cv::Mat::zeros(roi.size(), CV_8UC1);
  for (const Part& part : parts) fill(labels, part.outline, roi.tl(), cv::Scalar(part.label));
  for (int y = 0; y < roi.height; ++y) {
    const auto* label = labels.ptr<std::uint8_t>(y);
    auto* pixel = image.ptr<cv::Vec3f>(roi.y + y) + roi.x;
    auto* owner = ids.ptr<std::uint8_t>(roi.y + y) + roi.x;
    for (int x = 0; x < roi.width; ++x) {
      if (label[x] == 0) continue;
      const cv::Vec3d c = shade(object, label[x], roi.x + x, roi.y + y, light_x);
      pixel[x] = cv::Vec3f(float(c[0]), float(c[1]), float(c[2]));
      owner[x] = id;
    }
  }
}

void draw_shadow(const SceneObject& object, double light_x, cv::Mat& shade) {
  fill(shade, shadow_outline(object, light_x), {0, 0}, cv::Scalar(0.55));
}

}  // namespace cgpip::detail
