// The directional albedo of KHR_materials_anisotropy's GGX lobe (alpha_t along its direction,
// alpha_b across), split by Fresnel as the isotropic tables' (ggx_tables.h), for the albedo
// scaling and the Kulla-Conty compensation of anisotropic materials: the isotropic roughness's
// tables left a strongly brushed white metal a third of its energy short.
#pragma once

#include "shading/ggx_tables.h"

namespace gabortrace::ggx {

// E(f0) = f0 (a - b) + b of the single-scattering lobe seen from cos(theta) mu and azimuth phi
// in the lobe's frame (x along alpha_t), multilinear in a table over mu, |phi| folded into a
// quarter turn, and both roughnesses (sqrt of alpha), integrated once, on first use (16 x 16 x
// 12 x 12 entries of 12 x 12 stratified visible normals, fixed hashes: 0.5 s on a busy core).
AlbedoTerms anisotropicAlbedoTerms(float mu, float phi, float alphaT, float alphaB);
// The same from scratch at one direction, for the table and its test.
AlbedoTerms integrateAnisotropicAlbedo(float mu, float phi, float alphaT, float alphaB, int strata);

}  // namespace gabortrace::ggx
