// Candidate views and the camera model. A view is a pose (position, viewing
// direction, up) and a cost; all views share one camera (Tamassia §III-A:
// field-of-view pyramid eq. 1, resolution limit eq. 2, focus limit eq. 3,
// angle of incidence eq. 4).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "mesh/mesh.hpp"

namespace vp {

struct Camera {
  double hfov_deg = 60.0;       // full horizontal field of view (eq. 1 uses fov/2)
  double vfov_deg = 45.0;       // full vertical field of view
  double near = 0.0;            // focus limit delta_min (eq. 3); <0: automatic
  double far = 0.0;             // resolution limit delta_max (eq. 2); <=0: automatic
  double incidence_deg = 70.0;  // epsilon of eq. 4: max angle between face normal and direction to camera
  int width = 128;              // image size for the `pixels` sampling mode
  int height = 96;

  // Throws InputError (source = where the values came from) unless
  // 0 < fov < 180, 0 <= near < far, 0 < incidence <= 90, width, height >= 1.
  void validate(const std::string& source) const;
};

// Parses "hfov=60,vfov=45,near=0.1,far=10,incidence=70,width=128,height=96";
// omitted keys keep the values of `base`.
Camera parse_camera(const std::string& spec, Camera base = {});

// Automatic limits for a scene of bounding radius r: near = 0.01 r, far = 4 r.
void resolve_camera_limits(Camera& cam, const Aabb& scene_bounds);

struct View {
  Vec3 position = Vec3::Zero();
  Vec3 direction = Vec3::UnitX();  // unit
  Vec3 up = Vec3::UnitZ();         // roll reference; need not be orthogonal to direction
  double cost = 1.0;
};

// Orthonormal camera frame of a view: forward = direction, right = forward x up.
struct CameraFrame {
  Vec3 forward, right, up;
};
CameraFrame camera_frame(const View& v);

// Candidate view generators (docs/cli.md):
//   sphere:N[,radius=F]            Fibonacci sphere of radius F x bounding radius (default 2), looking at the centre
//   hemisphere:N[,radius=F,min_elevation=DEG]  the upper half (above the centre) of that sphere
//   normals:N[,standoff=D,seed=S]  at area-sampled faces, D along the normal, looking back
//   grid:[spacing=D,height=H,yaw=K,pitch=DEG;DEG..]  ground poses on a horizontal grid
//   file:PATH                      CSV (px,py,pz,dx,dy,dz[,ux,uy,uz][,cost]) or JSON
// Every generator but file takes up=x|y|z|-x|-y|-z (default z): the scene's
// up axis, which sets "upper", "horizontal" and the cameras' roll.
std::vector<View> generate_views(const std::string& spec, const TriMesh& mesh);

// The rotation taking +z to the up axis named x, y, z, -x, -y or -z
// (InputError naming `what` otherwise).
Eigen::Matrix3d up_rotation(const std::string& axis, const std::string& what);

// The up axis a generator spec names (up=...), else "z".
std::string up_axis_of(const std::string& spec);

// `spec` with up=axis added (extract --up): unchanged for an empty axis;
// InputError for an unknown axis, a file: generator or an up= already there.
std::string with_up_axis(const std::string& spec, const std::string& axis);

// Checks a generator's text (and reads its view file) without a mesh: the
// InputError generate_views would throw, thrown before any extraction.
void check_views_spec(const std::string& spec);
// The same for a camera's text: parsed and validated, automatic near and far
// standing for any values that satisfy near < far.
void check_camera_spec(const std::string& spec);

// Reads a view file (CSV or JSON by extension), throwing InputError with line.
std::vector<View> read_view_file(const std::string& path);
// The same from text already read (`json` selects the format); `source` names it in errors.
std::vector<View> parse_views(const std::string& text, bool json, const std::string& source);

}  // namespace vp
