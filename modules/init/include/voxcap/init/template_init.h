#pragma once
// A fallback initialisation (ours, beyond paper Sec. 3): the paper's needs a frame where the
// subject stands well separated (arms away from the torso, legs apart), which some captures never
// have (a walk with the arms by the body). Here a standing template of the subject's height
// (Drillis & Contini proportions) is placed on the voxels and fitted to them with the articulated
// fit:
//  - where: the centre of the voxels at torso height; how tall: the top of the voxels;
//  - which way: the shoulder band's widest horizontal direction is left-right; the template is
//    fitted facing both ways (the articulated fit, voxcap/fitting/articulated_fit.h), and the way
//    the soles point (feetPointing, init/sides.h) tells which is right where it lies within 45
//    degrees of the two facings; else the fitted feet and knees do: each foot's voxels (the lowest
//    6% of the height near the fitted ankle) lie ahead of its ankle, and a bent knee's shank lies
//    behind its thigh's line; when they do not tell, the lower fit cost wins.

#include <string>
#include <vector>

#include "voxcap/core/body_model.h"
#include "voxcap/core/camera.h"
#include "voxcap/core/voxel_grid.h"

namespace voxcap {

struct TemplateInit {
  bool ok = false;
  std::string reason;  // why not, when !ok; which way the subject was taken to face, when ok
  Skeleton pose;
  BodyModel model;
};

// `height` 0: from the voxels. `rays` and `volume`: the frame's silhouette rays and the carved
// volume, for the fit (articulated_fit.h; none: not used).
TemplateInit initFromTemplate(const LabelledCloud& cloud, const VoxelGrid& grid, double height = 0,
                              const std::vector<Ray>& rays = {}, const Box3d& volume = {});

}  // namespace voxcap
