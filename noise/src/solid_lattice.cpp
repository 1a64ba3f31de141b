// The 3D impulse lattice shared by surface and solid noise: its constants from the parameters,
// and one cell's impulses drawn from the cell's stream.
#include <cmath>
#include <numbers>

#include "solid_internal.h"

namespace gabor::detail {

Lattice3D makeLattice(const GaborParams& p, ImpulseOrientation orientation) {
    Lattice3D l;
    const double r = kernelRadius(p.a);
    l.r = static_cast<float>(r);
    // impulses per kernel / (4/3 pi r^3): that many impulses lie, on average, in the sphere of
    // radius r around any point, i.e. reach it.
    l.density = p.impulsesPerKernel / (4.0 / 3.0 * std::numbers::pi * r * r * r);
    l.meanPerCell = l.density * r * r * r;  // = 3 impulses per kernel / (4 pi)
    l.expMinusMean = std::exp(-l.meanPerCell);
    // As in 2D: P(count > mean + 12 sqrt(mean) + 16) is far below 1e-20.
    l.cap = static_cast<int>(std::ceil(l.meanPerCell + 12.0 * std::sqrt(l.meanPerCell) + 16.0));
    l.seed = p.seed;
    l.seeding = p.seeding;
    l.orientation = orientation;
    l.drawsMagnitude = p.type == NoiseType::BandLimited;
    l.magnitude = static_cast<float>(p.F0);
    l.magnitudeLo = static_cast<float>(p.F0Min);
    l.magnitudeSpan = static_cast<float>(p.F0Max) - l.magnitudeLo;
    l.angleLo = static_cast<float>(p.w0Min);
    l.angleSpan = static_cast<float>(p.w0Max) - l.angleLo;
    l.fixedAngle = static_cast<float>(p.w0);
    l.smooth = p.window == Window::Smooth;
    l.invR2 = 1.0f / (l.r * l.r);
    return l;
}

void drawCell(const Lattice3D& lattice, glm::ivec3 cell, CellImpulses3D& out) {
    int n = 0;
    Lcg rng = cellStream(lattice, cell, n);
    out.count = n;
    for (auto* a : {&out.u, &out.v, &out.w, &out.weight, &out.magnitude}) a->resize(n);
    out.dirX.clear();
    out.dirY.clear();
    out.dirZ.clear();
    out.angle.clear();
    for (int i = 0; i < n; ++i) {
        const RawImpulse d = drawImpulse(lattice, rng);
        out.u[i] = d.u;
        out.v[i] = d.v;
        out.w[i] = d.w;
        out.weight[i] = d.weight;
        out.magnitude[i] = d.magnitude;
        switch (lattice.orientation) {
            case ImpulseOrientation::Sphere: {
                const glm::vec3 v = sphereDirection(d.o0, d.o1);
                out.dirX.push_back(v.x);
                out.dirY.push_back(v.y);
                out.dirZ.push_back(v.z);
                break;
            }
            case ImpulseOrientation::PlaneAngle: out.angle.push_back(d.o0); break;
            case ImpulseOrientation::Fixed: break;
        }
    }
}

}  // namespace gabor::detail
