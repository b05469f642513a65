// The initial cross-parameterization (chapter 3.1.2): each patch mapped onto its base triangle
// by mean-value parameterization, boundaries placed by arc length along the base edges.
#pragma once

#include <vector>

#include "offline/crossparam/base_domain.h"
#include "offline/crossparam/layout.h"
#include "offline/crossparam/mean_value.h"

namespace boneless::crossparam {

// Location of every vertex of mesh `side` (0 = A, 1 = B) on the base domain. Interior
// vertices of a patch solve the mean-value system of that patch (convex boundary, so no
// triangle flips: Floater's theorem). Features sit on base corners, path vertices on base edges.
// `stretch_rounds` rounds of stretch reweighting follow the first solve; `weights` come back
// reweighted (still positive and normalised), for the smoothing to use.
std::vector<BaseLoc> parameterize_patches(const RefinableMesh& mesh, const Layout& layout, const BaseMesh& base,
                                          MeanValueWeights& weights, int side, int stretch_rounds);

}  // namespace boneless::crossparam
