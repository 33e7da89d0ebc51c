// The picture of a RenderScene (clients/render_scene.h) as SVG.
//
// Orthographic 3/4 view chosen from the grasp: the camera looks at the object from the
// palm's side, 40° around the approach axis towards the closing axis and 25° above the
// horizontal, so both fingers and the palm stand beside or in front of the object.
// Triangles facing away are culled; the rest are flat-shaded, coloured by cluster id,
// and painted far to near (painter's algorithm, by centroid depth; exact for a
// convex-ish closed surface, and the ones that overlap wrongly are hidden by nearer ones
// anyway). The gripper's boxes (gripper_boxes(), in G, placed by X_OG) are drawn as
// outlines over the mesh, solid where a ray towards the camera is free and dashed where
// the mesh hides them (first_front_hit on the mesh's BVH), then the pads' contact points
// and a three-line caption.
#pragma once

#include <string>

#include "clients/render_scene.h"

namespace quadgrasp::render {

struct SvgPicture {
  std::string svg;
  size_t triangles_drawn = 0;
};

// `caption_title` opens the caption's first line (the file name); size_px is the
// drawing's larger side before margins.
SvgPicture draw_svg(const RenderScene& scene, double size_px, const std::string& caption_title,
                    double level_m, bool table);

}  // namespace quadgrasp::render
