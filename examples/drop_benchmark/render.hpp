#pragma once
// A small software renderer for pictures of a fracture: no GPU, no window, no dependency but
// Eigen (and stb_image_write for the PNG). Z-buffered triangles, smooth shading of the outer
// surface and flat shading of the crack faces, a key light with a soft shadow (a shadow map
// filtered with a Poisson disk), a fill light and a sky/ground ambient, a floor at z = 0 that
// fades into the background, dark outlines where one piece ends, and 2x2 supersampling.
//
// World coordinates are metres, z up (as in drop_benchmark).

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "fracture/mesh/tri_mesh.hpp"

namespace render {

/// A triangle surface ready to draw: positions in its own frame, outer faces (smooth normals
/// from the outer faces around each vertex) and crack faces (flat).
struct Mesh {
  std::vector<Eigen::Vector3f> positions;      ///< (m)
  std::vector<Eigen::Vector3f> outer_normals;  ///< per vertex, from the outer faces only
  std::vector<Eigen::Vector3i> faces;
  std::vector<unsigned char> crack;                  ///< per face: 1 for a crack (interior) face
  Eigen::Vector3f center = Eigen::Vector3f::Zero();  ///< of the vertices (m)
  float radius = 0;                                  ///< bounding sphere about `center` (m)
  float volume = 0;                                  ///< enclosed (m^3; 0 for an open surface)
  int crack_faces = 0;
};

/// From a TriMesh (tags kCrackTag mark crack faces; untagged: all outer).
std::shared_ptr<const Mesh> make_mesh(const fracture::TriMesh<double>& surface);

/// One mesh placed in the world with its colours (linear RGB, 0..1).
struct Instance {
  std::shared_ptr<const Mesh> mesh;
  Eigen::Isometry3d world_from_mesh = Eigen::Isometry3d::Identity();
  Eigen::Vector3f outer_color{0.85f, 0.88f, 0.92f};
  Eigen::Vector3f crack_color{0.95f, 0.42f, 0.10f};
};

struct Camera {
  Eigen::Vector3d eye{2, -2, 1.5};
  Eigen::Vector3d target{0, 0, 0.2};
  double vertical_fov_deg = 30;
};

struct Settings {
  int width = 1280, height = 720;                      ///< of the image written (pixels)
  int supersample = 2;                                 ///< rendered at this multiple, then box-filtered
  Eigen::Vector3d light_direction{-0.45, -0.35, 1.0};  ///< towards the key light (normalized inside)
  int shadow_map = 1536;                               ///< texels per side
  double shadow_softness = 0.012;                      ///< radius of the shadow filter (m)
  bool outlines = true;                                ///< dark lines where one piece ends
  double floor_fade_start = 2.5, floor_fade_end = 6;   ///< distance from the camera target (m) where the floor fades out
  double grid = 0.25;                                  ///< floor grid spacing (m); 0: none
};

/// An 8-bit RGB image.
struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;  ///< row-major, top row first
};

/// Renders the instances over the floor.
Image render(const std::vector<Instance>& scene, const Camera& camera, const Settings& settings = {});

/// A camera looking at `target` from azimuth/elevation (degrees; azimuth 0 looks along +y, so the
/// camera stands on -y) at a distance that fits a sphere of `radius` (m) into the image.
Camera frame_sphere(const Eigen::Vector3d& target, double radius, double azimuth_deg, double elevation_deg, const Settings& settings,
                    double vertical_fov_deg = 30);

/// Writes the image as PNG; false when the file cannot be written.
bool write_png(const std::string& path, const Image& image);

/// CPU time of the calling thread (ms), to time a render on a busy machine.
double thread_cpu_ms();

/// A pleasant colour for piece i of n: porcelain white with a slight hue of its own (linear RGB).
Eigen::Vector3f piece_color(int i);

}  // namespace render
