/* ompl_grasp: approach rules for convex polyhedra (faces, opposite faces, directions, round faces). */
#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include "ApproachRulesInternal.h"

namespace ompl_grasp
{
    namespace detail
    {
        namespace
        {
            constexpr double kPi = 3.14159265358979323846;
            constexpr double kInf = std::numeric_limits<double>::infinity();
            // faces whose normals are within 10 deg of anti-parallel count as opposite
            const double kOppositeCos = std::cos(10.0 * kPi / 180.0);

            using Poly = ConvexPolyhedronPrimitive;

            /* What the open spread-0 fingers straddle on the approach along G z = R.col(2) onto \a p: the object's
               extent across G x about the approach line and along G y, over its part from the nearest point to
               \a band past \a p (the fingers' length); the depth (past p) where it is widest across G x. The
               section of a convex polyhedron by a slab is the hull of its vertices and its edges' crossings of
               the slab's planes, so these are exact. */
            struct Straddle
            {
                double width{0.0}, lever{0.0}, rollSpan{0.0};
            };

            Straddle straddle(const Poly &poly, const Eigen::Vector3d &p, const Eigen::Matrix3d &R, double band)
            {
                const Eigen::Vector3d x = R.col(0), y = R.col(1), z = R.col(2);
                double across = 0.0, along = 0.0, lever = 0.0;
                auto add = [&](const Eigen::Vector3d &q, double depth)
                {
                    const double a = std::abs(x.dot(q - p));
                    if (a > across)
                        across = a, lever = depth;
                    along = std::max(along, std::abs(y.dot(q - p)));
                };
                const std::vector<Eigen::Vector3d> &v = poly.hullVertices();
                for (const Eigen::Vector3d &q : v)
                {
                    const double d = z.dot(q - p);
                    if (d <= band)
                        add(q, d);
                }
                for (const auto &e : poly.edges())
                {
                    const Eigen::Vector3d &a = v[static_cast<std::size_t>(e.first)], &b = v[static_cast<std::size_t>(e.second)];
                    const double da = z.dot(a - p), db = z.dot(b - p);
                    if ((da - band) * (db - band) < 0.0)
                    {
                        const double s = (band - da) / (db - da);
                        add(a + s * (b - a), band);
                    }
                }
                return {2.0 * across, std::max(lever, 1e-3), 2.0 * along};
            }

            /* Whether q (on the face's plane) is inside its polygon by at least \a margin. */
            bool insideFace(const Poly::Face &f, const Eigen::Vector3d &q, double margin)
            {
                const std::size_t n = f.polygon.size();
                for (std::size_t i = 0; i < n; ++i)
                {
                    const Eigen::Vector3d &a = f.polygon[i], &b = f.polygon[(i + 1) % n];
                    const Eigen::Vector3d inward = f.normal.cross(b - a).normalized();
                    if (inward.dot(q - a) < margin)
                        return false;
                }
                return true;
            }

            /* Half of the face's extent along the unit in-plane \a u through \a c, a point on the face (the smaller
               side). */
            double halfExtent(const Poly::Face &f, const Eigen::Vector3d &c, const Eigen::Vector3d &u)
            {
                double lo = kInf, hi = kInf;
                const std::size_t n = f.polygon.size();
                for (std::size_t i = 0; i < n; ++i)
                {
                    // where the ray c + s u crosses the edge's line (s > 0) or c - s u (s < 0)
                    const Eigen::Vector3d &a = f.polygon[i], &b = f.polygon[(i + 1) % n];
                    const Eigen::Vector3d inward = f.normal.cross(b - a).normalized();
                    const double rate = inward.dot(u), gap = inward.dot(c - a);
                    if (rate < -1e-12)
                        hi = std::min(hi, gap / -rate);
                    else if (rate > 1e-12)
                        lo = std::min(lo, gap / rate);
                }
                return std::max(0.0, std::min(lo, hi));
            }

            /* Faces the rules use: big enough to put the palm on (1 cm^2 and 1 % of the surface; docs/BENCHMARKS.md has
               the A/B of a larger threshold). */
            std::vector<int> usableFaces(const Poly &poly)
            {
                std::vector<int> out;
                const double minArea = std::max(1e-4, 0.01 * poly.surfaceArea());
                for (std::size_t f = 0; f < poly.faces().size() && out.size() < 64; ++f)
                    if (poly.faces()[f].area >= minArea)
                        out.push_back(static_cast<int>(f));
                return out;
            }

            /* G x directions worth trying on a face: its polygon's principal axes and edge normals, and the normals
               of opposite face pairs that lie in its plane (within 10 deg). Unit, in the plane, deduplicated. */
            std::vector<Eigen::Vector3d> closingDirections(const Poly &poly, const Poly::Face &f)
            {
                std::vector<Eigen::Vector3d> dirs;
                auto push = [&](Eigen::Vector3d d)
                {
                    d -= d.dot(f.normal) * f.normal;
                    if (d.norm() < 1e-9)
                        return;
                    d.normalize();
                    for (const Eigen::Vector3d &e : dirs)
                        if (std::abs(e.dot(d)) > std::cos(5.0 * kPi / 180.0))
                            return;
                    dirs.push_back(d);
                };
                Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
                for (const Eigen::Vector3d &q : f.polygon)
                    cov += (q - f.centroid) * (q - f.centroid).transpose();
                Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
                push(eig.eigenvectors().col(2));
                push(f.normal.cross(eig.eigenvectors().col(2)));
                const std::size_t n = f.polygon.size();
                for (std::size_t i = 0; i < n; ++i)
                    push(f.normal.cross(f.polygon[(i + 1) % n] - f.polygon[i]));
                for (const Poly::Face &g : poly.faces())
                    if (std::abs(g.normal.dot(f.normal)) < std::sin(10.0 * kPi / 180.0))
                        push(g.normal);
                return dirs;
            }

            /** Onto the usable faces along their normals, G x along the direction in the face that needs the
                narrowest grip (or, \a longSide, the one perpendicular to it), spread 0. */
            class PolyFaceRule final : public ApproachRule
            {
            public:
                PolyFaceRule(std::string name, double weight, std::shared_ptr<const Poly> poly, bool longSide,
                             const ApproachOptions &o, double aperture)
                  : ApproachRule(std::move(name), weight, spread::twoOpposingOne, false), poly_(std::move(poly))
                {
                    const double band = o.hand->fingerLength;
                    for (int fi : usableFaces(*poly_))
                    {
                        const Poly::Face &f = poly_->faces()[static_cast<std::size_t>(fi)];
                        // the grip is centred where the centre of mass projects onto the face when that is on it
                        // (a grip far from it lets the object turn in the hand), else on the face's centroid
                        const Eigen::Vector3d com = poly_->centerOfMass();
                        const Eigen::Vector3d below = com - (f.normal.dot(com) + f.offset) * f.normal;
                        const Eigen::Vector3d centre = insideFace(f, below, o.edgeMargin) ? below : f.centroid;
                        double best = kInf;
                        Eigen::Vector3d bestX = Eigen::Vector3d::Zero();
                        for (const Eigen::Vector3d &x : closingDirections(*poly_, f))
                        {
                            const double w = straddle(*poly_, centre, frameFromZX(-f.normal, x), band).width;
                            if (w < best - 1e-9)
                                best = w, bestX = x;
                        }
                        if (!std::isfinite(best))
                            continue;
                        Site s;
                        s.face = fi;
                        s.centre = centre;
                        s.x = longSide ? Eigen::Vector3d(f.normal.cross(bestX)) : bestX;
                        const Eigen::Matrix3d R = frameFromZX(-f.normal, s.x);
                        const Straddle st = straddle(*poly_, centre, R, band);
                        if (st.width > aperture || (longSide && st.width <= best + 1e-9))
                            continue;  // the long side only where it is another grip
                        s.width = st.width;
                        s.lever = st.lever;
                        s.rollSpan = st.rollSpan;
                        s.xOffset = std::min(acrossOffsetLimit(st.width, 3, o),
                                             std::max(0.0, halfExtent(f, centre, s.x) - o.edgeMargin));
                        s.yOffset = std::min(o.maxSurfaceOffset, std::max(0.0, halfExtent(f, centre, R.col(1)) - o.edgeMargin));
                        s.margin = o.edgeMargin;
                        sites_.push_back(s);
                        for (bool flipped : {false, true})
                            base_.push_back(frameFor(s, centre, flipped));
                    }
                }

                void sample(ompl::RNG &rng, NominalFrame &frame) const override
                {
                    const Site &s = sites_[static_cast<std::size_t>(rng.uniformInt(0, static_cast<int>(sites_.size()) - 1))];
                    const Poly::Face &f = poly_->faces()[static_cast<std::size_t>(s.face)];
                    const bool flipped = flip(rng);
                    const Eigen::Vector3d y = f.normal.cross(s.x);  // G y of the unflipped frame, up to sign
                    Eigen::Vector3d p = s.centre;
                    for (int attempt = 0; attempt < 8; ++attempt)
                    {
                        const Eigen::Vector3d q = s.centre + rng.uniformReal(-s.xOffset, s.xOffset) * s.x +
                                                  rng.uniformReal(-s.yOffset, s.yOffset) * y;
                        if (insideFace(f, q, std::min(s.margin, 0.5 * s.yOffset)))
                        {
                            p = q;
                            break;
                        }
                    }
                    frame = frameFor(s, p, flipped);
                }

            private:
                struct Site
                {
                    int face{0};
                    Eigen::Vector3d centre, x;
                    double width{0.0}, lever{0.0}, rollSpan{0.0}, xOffset{0.0}, yOffset{0.0}, margin{0.0};
                };

                NominalFrame frameFor(const Site &s, const Eigen::Vector3d &p, bool flipped) const
                {
                    const Poly::Face &f = poly_->faces()[static_cast<std::size_t>(s.face)];
                    return {p, frameFromZX(-f.normal, flipped ? Eigen::Vector3d(-s.x) : s.x), s.width, s.lever,
                            s.rollSpan, 3};
                }

                std::shared_ptr<const Poly> poly_;
                std::vector<Site> sites_;
            };

            /** Side grasps across two opposite (near-)parallel faces: G x along their common normal, the hand
                approaching perpendicular to it from \a azimuths directions, aimed at the middle of the pair. */
            class OppositeFacesRule final : public ApproachRule
            {
            public:
                OppositeFacesRule(std::string name, double weight, std::shared_ptr<const Poly> poly, int azimuths,
                                  const ApproachOptions &o, double aperture)
                  : ApproachRule(std::move(name), weight, spread::twoOpposingOne, false)
                  , poly_(std::move(poly))
                  , band_(o.hand->fingerLength)
                  , aperture_(aperture)
                {
                    const std::vector<int> faces = usableFaces(*poly_);
                    for (std::size_t a = 0; a < faces.size(); ++a)
                        for (std::size_t b = a + 1; b < faces.size(); ++b)
                        {
                            const Poly::Face &fa = poly_->faces()[static_cast<std::size_t>(faces[a])];
                            const Poly::Face &fb = poly_->faces()[static_cast<std::size_t>(faces[b])];
                            if (fa.normal.dot(fb.normal) > -kOppositeCos)
                                continue;
                            Pair pair;
                            pair.m = (fa.normal - fb.normal).normalized();
                            pair.centre = 0.5 * (fa.centroid + fb.centroid);
                            // the line through the centre along m must cross both faces
                            auto onFace = [&](const Poly::Face &f)
                            {
                                const Eigen::Vector3d q =
                                    pair.centre - (f.normal.dot(pair.centre) + f.offset) / f.normal.dot(pair.m) *
                                                      pair.m;
                                return insideFace(f, q, 0.0);
                            };
                            if (!onFace(fa) || !onFace(fb))
                                continue;
                            // aimed at the centre of mass where the line through it crosses both faces too
                            const Eigen::Vector3d mid = pair.centre;
                            pair.centre = poly_->centerOfMass();
                            if (!onFace(fa) || !onFace(fb))
                                pair.centre = mid;
                            const Poly::Face &small = fa.area <= fb.area ? fa : fb;
                            Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
                            for (const Eigen::Vector3d &q : small.polygon)
                                cov += (q - small.centroid) * (q - small.centroid).transpose();
                            Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
                            Eigen::Vector3d ref = eig.eigenvectors().col(2);
                            ref = (ref - ref.dot(pair.m) * pair.m).normalized();
                            pair.ref = ref;
                            pair.small = small;
                            pair.onSmall = pair.centre - (small.normal.dot(pair.centre) + small.offset) /
                                                             small.normal.dot(pair.m) * pair.m;
                            pair.margin = o.edgeMargin;
                            pair.maxOffset = o.maxSurfaceOffset;
                            const std::size_t before = base_.size();
                            for (int k = 0; k < azimuths; ++k)
                                for (bool flipped : {false, true})
                                {
                                    NominalFrame f;
                                    if (frameFor(pair, 2.0 * kPi * k / azimuths, 0.0, flipped, f))
                                        base_.push_back(f);
                                }
                            if (base_.size() > before)
                                pairs_.push_back(std::move(pair));
                        }
                }

                void sample(ompl::RNG &rng, NominalFrame &frame) const override
                {
                    for (int attempt = 0; attempt < 16; ++attempt)
                    {
                        const Pair &p = pairs_[static_cast<std::size_t>(rng.uniformInt(0, static_cast<int>(pairs_.size()) - 1))];
                        const double phi = rng.uniformReal(0.0, 2.0 * kPi);
                        // slide along the pair's faces, perpendicular to the approach, within the smaller face
                        const Eigen::Vector3d d = std::cos(phi) * p.ref + std::sin(phi) * p.m.cross(p.ref);
                        const Eigen::Vector3d side = p.m.cross(d);
                        const double reach = std::min(p.maxOffset, std::max(0.0, halfExtent(p.small, p.onSmall, side) - p.margin));
                        if (frameFor(p, phi, rng.uniformReal(-reach, reach), flip(rng), frame))
                            return;
                    }
                    frame = base_[static_cast<std::size_t>(rng.uniformInt(0, static_cast<int>(base_.size()) - 1))];
                }

            private:
                struct Pair
                {
                    Eigen::Vector3d m, centre, ref;
                    Poly::Face small;
                    Eigen::Vector3d onSmall;  ///< the aim projected onto the smaller face
                    double margin{0.0}, maxOffset{0.0};
                };

                /* Approach from direction d(phi) (toward the pair's centre shifted by \a offset along m x d). */
                bool frameFor(const Pair &p, double phi, double offset, bool flipped, NominalFrame &frame) const
                {
                    const Eigen::Vector3d d = std::cos(phi) * p.ref + std::sin(phi) * p.m.cross(p.ref);
                    const Eigen::Vector3d aim = p.centre + offset * p.m.cross(d);
                    const double far = 2.0 * poly_->boundingRadius() + 1.0;
                    double t = 0.0;
                    if (!poly_->rayEntry(aim + far * d, -d, t))
                        return false;
                    const Eigen::Vector3d hit = aim + (far - t) * d;
                    const Eigen::Matrix3d R = frameFromZX(-d, flipped ? Eigen::Vector3d(-p.m) : p.m);
                    const Straddle st = straddle(*poly_, hit, R, band_);
                    if (st.width > aperture_)
                        return false;
                    frame = {hit, R, st.width, st.lever, st.rollSpan, 2};  // the tilt and the roll
                    return true;
                }

                std::shared_ptr<const Poly> poly_;
                double band_, aperture_;
                std::vector<Pair> pairs_;
            };

            /** Through the centre of mass along each direction of the direction set (sample(): a uniform direction),
                G x at the roll (of 4, 45 deg apart) that needs the narrowest grip, spread 0: for hulls without big
                faces (a scanned, rounded part) and to reach edges and corners. */
            class PolyDirectionsRule final : public ApproachRule
            {
            public:
                PolyDirectionsRule(std::string name, double weight, std::shared_ptr<const Poly> poly,
                                   const std::vector<Eigen::Vector3d> &dirs, const ApproachOptions &o, double aperture)
                  : ApproachRule(std::move(name), weight, spread::twoOpposingOne, false)
                  , poly_(std::move(poly))
                  , band_(o.hand->fingerLength)
                  , aperture_(aperture)
                {
                    for (const Eigen::Vector3d &d : dirs)
                        for (bool flipped : {false, true})
                        {
                            NominalFrame f;
                            if (frameFor(d, flipped, f))
                                base_.push_back(f);
                        }
                }

                void sample(ompl::RNG &rng, NominalFrame &frame) const override
                {
                    for (int attempt = 0; attempt < 16; ++attempt)
                        if (frameFor(sampleUnitVector(rng), flip(rng), frame))
                            return;
                    frame = base_[static_cast<std::size_t>(rng.uniformInt(0, static_cast<int>(base_.size()) - 1))];
                }

            private:
                bool frameFor(const Eigen::Vector3d &d, bool flipped, NominalFrame &frame) const
                {
                    const Eigen::Vector3d c = poly_->centerOfMass();
                    const double far = 2.0 * (poly_->boundingRadius() + c.norm()) + 1.0;
                    double t = 0.0;
                    if (!poly_->rayEntry(c + far * d, -d, t))
                        return false;
                    const Eigen::Vector3d hit = c + (far - t) * d;
                    Eigen::Vector3d hint = Eigen::Vector3d::UnitX();
                    for (int i = 1; i < 3; ++i)
                        if (std::abs(d[i]) < std::abs(hint.dot(d)))
                            hint = Eigen::Vector3d::Unit(i);
                    const Eigen::Matrix3d R0 = frameFromZX(-d, hint);
                    double best = kInf;
                    Eigen::Matrix3d bestR = R0;
                    Straddle bestS;
                    for (int k = 0; k < 4; ++k)
                    {
                        const Eigen::Matrix3d R = R0 * Eigen::AngleAxisd(0.25 * kPi * k, Eigen::Vector3d::UnitZ());
                        const Straddle st = straddle(*poly_, hit, R, band_);
                        if (st.width < best - 1e-9)
                            best = st.width, bestR = R, bestS = st;
                    }
                    if (best > aperture_)
                        return false;
                    if (flipped)
                    {
                        bestR.col(0) = -bestR.col(0);
                        bestR.col(1) = -bestR.col(1);
                    }
                    frame = {hit, bestR, bestS.width, bestS.lever, bestS.rollSpan, 2};
                    return true;
                }

                std::shared_ptr<const Poly> poly_;
                double band_, aperture_;
            };

            /** Onto a face whose polygon is round (6 or more corners, inscribed / circumscribed radius about its
                centroid >= 0.85: a hexagonal or octagonal cap) along its normal, circle preshape, any roll. */
            class RoundFaceRule final : public ApproachRule
            {
            public:
                RoundFaceRule(std::string name, double weight, std::shared_ptr<const Poly> poly, const ApproachOptions &o,
                              double circleAperture)
                  : ApproachRule(std::move(name), weight, spread::circle, true), poly_(std::move(poly))
                {
                    for (int fi : usableFaces(*poly_))
                    {
                        const Poly::Face &f = poly_->faces()[static_cast<std::size_t>(fi)];
                        const std::size_t n = f.polygon.size();
                        if (n < 6)
                            continue;
                        double rOut = 0.0, rIn = kInf;
                        for (std::size_t i = 0; i < n; ++i)
                        {
                            const Eigen::Vector3d &a = f.polygon[i], &b = f.polygon[(i + 1) % n];
                            rOut = std::max(rOut, (a - f.centroid).norm());
                            rIn = std::min(rIn, f.normal.cross(b - a).normalized().dot(f.centroid - a));
                        }
                        if (rIn < 0.85 * rOut || 2.0 * rOut > circleAperture || 2.0 * rIn < o.hand->circleMinWidth)
                            continue;
                        faces_.push_back(fi);
                        offsets_.push_back(std::min(o.maxSurfaceOffset, std::max(0.0, rIn - o.edgeMargin)));
                        const Eigen::Vector3d u = f.normal.cross(f.polygon[0] - f.centroid).normalized();
                        for (int k = 0; k < 4; ++k)
                        {
                            const Eigen::Vector3d x = Eigen::AngleAxisd(0.5 * kPi * k, f.normal) * u;
                            base_.push_back({f.centroid, frameFromZX(-f.normal, x), 0.0, 0.0, 0.0, 1});
                        }
                    }
                }

                void sample(ompl::RNG &rng, NominalFrame &frame) const override
                {
                    const int i = rng.uniformInt(0, static_cast<int>(faces_.size()) - 1);
                    const Poly::Face &f = poly_->faces()[static_cast<std::size_t>(faces_[static_cast<std::size_t>(i)])];
                    frame = base_[static_cast<std::size_t>(4 * i)];
                    const double rho = offsets_[static_cast<std::size_t>(i)] * std::sqrt(rng.uniform01());
                    const double angle = rng.uniformReal(0.0, 2.0 * kPi);
                    frame.p_OT = f.centroid + rho * (std::cos(angle) * frame.R_OG.col(0) + std::sin(angle) * frame.R_OG.col(1));
                }

            private:
                std::shared_ptr<const Poly> poly_;
                std::vector<int> faces_;
                std::vector<double> offsets_;
            };
        }  // namespace

        void addPolyhedronRules(std::vector<std::shared_ptr<const ApproachRule>> &rules,
                                std::shared_ptr<const ConvexPolyhedronPrimitive> polyhedron, const ApproachOptions &o,
                                double aperture, double circleAperture)
        {
            rules.push_back(std::make_shared<PolyFaceRule>("polyhedron_face", 1.0, polyhedron, false, o, aperture));
            rules.push_back(
                std::make_shared<PolyFaceRule>("polyhedron_face_long_side", 0.25, polyhedron, true, o, aperture));
            rules.push_back(std::make_shared<OppositeFacesRule>("polyhedron_opposite_faces", 0.25, polyhedron,
                                                                o.sideAzimuths, o, aperture));
            rules.push_back(std::make_shared<PolyDirectionsRule>("polyhedron_directions", 0.25, polyhedron,
                                                                 directionSet(o.directionCount), o, aperture));
            rules.push_back(
                std::make_shared<RoundFaceRule>("polyhedron_round_face", 0.5, polyhedron, o, circleAperture));
        }
    }  // namespace detail
}  // namespace ompl_grasp
