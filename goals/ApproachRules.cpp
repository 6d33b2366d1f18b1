#include "ompl_grasp/goals/ApproachRules.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "ompl_grasp/Error.h"
#include "ApproachRulesInternal.h"

namespace ompl_grasp
{
    namespace
    {
        constexpr double kPi = 3.14159265358979323846;
        constexpr double kTwoPi = 2.0 * kPi;

        /* The coordinate axis least aligned with d (lowest index on ties): never parallel to d. */
        Eigen::Vector3d leastAlignedAxis(const Eigen::Vector3d &d)
        {
            int best = 0;
            for (int i = 1; i < 3; ++i)
                if (std::abs(d[i]) < std::abs(d[best]))
                    best = i;
            return Eigen::Vector3d::Unit(best);
        }

        /* The axis (other than \a axis) with the smaller semi-axis (lower index on ties). */
        int shorterOtherAxis(const Eigen::Vector3d &semiAxes, int axis)
        {
            const int j = std::min((axis + 1) % 3, (axis + 2) % 3), k = std::max((axis + 1) % 3, (axis + 2) % 3);
            return semiAxes[k] < semiAxes[j] ? k : j;
        }

        void checkFinite(const char *field, double value, double lower, bool lowerInclusive)
        {
            if (!std::isfinite(value) || value < lower || (!lowerInclusive && value == lower))
                throwError("ApproachOptions.", field, " must be finite and ", lowerInclusive ? ">= " : "> ", lower,
                           ", got ", value);
        }
    }  // namespace

    using detail::acrossOffsetLimit;
    using detail::directionSet;
    using detail::frameFromZX;
    using detail::jitterBudget;

    namespace detail
    {
        /** \brief Through the centre of a sphere of radius r; with separation s > 0, the two hemispheres of a
            capsule end centred at (0, 0, +-s), each for the directions pointing out of it. */
        class SphereDirectionsRule final : public ApproachRule
        {
        public:
            SphereDirectionsRule(std::string name, double weight, double radius, double separation, bool fits,
                                 const std::vector<Eigen::Vector3d> &dirs, double spread = spread::circle)
              : ApproachRule(std::move(name), weight, spread, spread != spread::twoOpposingOne)
              , radius_(radius)
              , separation_(separation)
            {
                if (!fits)
                    return;
                for (const auto &d : dirs)
                    if (separation_ == 0.0 || std::abs(d.z()) > 1e-12)
                    {
                        base_.push_back(frameFor(d, false));
                        if (!anyRoll())
                            base_.push_back(frameFor(d, true));
                    }
            }

            void sample(ompl::RNG &rng, NominalFrame &frame) const override
            {
                const Eigen::Vector3d d = sampleUnitVector(rng);
                frame = frameFor(d, !anyRoll() && flip(rng));
            }

        private:
            /* Circle preshape: G x along the coordinate axis least aligned with d. Two-opposing-one: G y (the
               F1/F2 pair) along the projection of O z, so that from the side the fingers close in O's x-y plane
               (around a ball resting on a support below it); near +-z, G x along the least aligned axis. */
            NominalFrame frameFor(const Eigen::Vector3d &d, bool flipped) const
            {
                const Eigen::Vector3d c(0.0, 0.0, separation_ > 0.0 ? std::copysign(separation_, d.z()) : 0.0);
                Eigen::Matrix3d R;
                const Eigen::Vector3d yHint = Eigen::Vector3d::UnitZ() - d.z() * d;
                if (anyRoll() || yHint.norm() < 0.2)
                    R = frameFromZX(-d, leastAlignedAxis(d));
                else
                    R = frameFromZX(-d, yHint.normalized().cross(-d));  // x = y cross z
                if (flipped)
                {
                    R.col(0) = -R.col(0);
                    R.col(1) = -R.col(1);
                }
                NominalFrame frame{c + radius_ * d, R};
                if (!anyRoll())
                {
                    // every section of a ball is a disc: the roll does not change the width
                    frame.width = 2.0 * radius_;
                    frame.lever = radius_;
                    frame.jitters = 1;  // the tilt (the direction passes through the centre, the roll is free)
                }
                return frame;
            }

            double radius_, separation_;
        };

        /** \brief Side of a solid of revolution with straight generatrix from (rb, zb) to (rt, zt) in the (r, z)
            half-plane: against the side normal toward the axis, G y along +-generatrix, spread 0. The target is
            at fraction t in [tLo, tHi] along the generatrix. */
        class RevolvedSideRule final : public ApproachRule
        {
        public:
            /* \a band: half of the fingers' extent along the generatrix (HandGeometry::pairHalfWidth). */
            RevolvedSideRule(std::string name, double weight, double zb, double zt, double rb, double rt, double tLo,
                             double tHi, int azimuths, int levels, double band)
              : ApproachRule(std::move(name), weight, spread::twoOpposingOne, false)
              , zb_(zb)
              , zt_(zt)
              , rb_(rb)
              , rt_(rt)
              , tLo_(tLo)
              , tHi_(tHi)
              , band_(band)
            {
                const double length = std::hypot(zt - zb, rt - rb);
                normal_ = Eigen::Vector2d(zt - zb, rb - rt) / length;
                generatrix_ = Eigen::Vector2d(rt - rb, zt - zb) / length;
                if (!(tLo_ <= tHi_))
                    return;
                for (int j = 0; j < levels; ++j)
                {
                    const double t = tLo_ + (tHi_ - tLo_) * (j + 0.5) / levels;
                    for (int k = 0; k < azimuths; ++k)
                        for (bool flipped : {false, true})
                            base_.push_back(frameFor(kTwoPi * k / azimuths, t, flipped));
                }
            }

            void sample(ompl::RNG &rng, NominalFrame &frame) const override
            {
                const double phi = rng.uniformReal(0.0, kTwoPi);
                const double t = rng.uniformReal(tLo_, tHi_);
                frame = frameFor(phi, t, flip(rng));
            }

        private:
            NominalFrame frameFor(double phi, double t, bool flipped) const
            {
                const Eigen::Vector3d u(std::cos(phi), std::sin(phi), 0.0);
                const Eigen::Vector3d p =
                    (rb_ + (rt_ - rb_) * t) * u + (zb_ + (zt_ - zb_) * t) * Eigen::Vector3d::UnitZ();
                const Eigen::Vector3d n = normal_.x() * u + normal_.y() * Eigen::Vector3d::UnitZ();
                const Eigen::Vector3d g = generatrix_.x() * u + generatrix_.y() * Eigen::Vector3d::UnitZ();
                const Eigen::Vector3d z = -n;
                const Eigen::Vector3d y = flipped ? Eigen::Vector3d(-g) : g;
                NominalFrame frame;
                frame.p_OT = p;
                frame.R_OG.col(0) = y.cross(z);
                frame.R_OG.col(1) = y;
                frame.R_OG.col(2) = z;
                // the widest radius in the fingers' band along the generatrix; the approach is tilted by the
                // half-angle from the horizontal, toward where the side widens: the fingers reach the axis where the
                // side's radius is that / cos^2 of it (exact for a cylinder)
                const double rho = rb_ + (rt_ - rb_) * t + band_ * std::abs(generatrix_.x()), c = normal_.x();
                frame.width = 2.0 * rho / (c * c);
                frame.lever = rho / c;
                frame.rollSpan = std::numeric_limits<double>::infinity();
                frame.jitters = 2;  // the tilt and the roll (the target is on the normal through the axis)
                return frame;
            }

            double zb_, zt_, rb_, rt_, tLo_, tHi_, band_;
            Eigen::Vector2d normal_, generatrix_;
        };

        /** \brief Onto a flat cap at height zc with outward normal sigma z (or onto an apex: offsetRadius 0),
            circle preshape, any roll; base rolls 0, 90, 180, 270 deg. */
        class CapRule final : public ApproachRule
        {
        public:
            /* \a width, \a lever: what the spread-0 fingers straddle (the cap's diameter, over the side's depth);
               0 for the circle preshape. */
            CapRule(std::string name, double weight, double zc, double sigma, double offsetRadius, bool fits,
                    double spreadAngle = spread::circle, double width = 0.0, double lever = 0.0)
              : ApproachRule(std::move(name), weight, spreadAngle, true)
              , zc_(zc)
              , sigma_(sigma)
              , offsetRadius_(offsetRadius)
            {
                if (!fits)
                    return;
                for (int k = 0; k < 4; ++k)
                {
                    const double roll = 0.5 * kPi * k;
                    base_.push_back({Eigen::Vector3d(0.0, 0.0, zc_),
                                     frameFromZX(Eigen::Vector3d(0.0, 0.0, -sigma_),
                                                 Eigen::Vector3d(std::cos(roll), std::sin(roll), 0.0)),
                                     width, lever, 0.0, 2});  // the offset and the tilt (a round cap: any roll)
                }
            }

            void sample(ompl::RNG &rng, NominalFrame &frame) const override
            {
                const double rho = offsetRadius_ * std::sqrt(rng.uniform01());
                const double angle = rng.uniformReal(0.0, kTwoPi);
                frame = base_.front();
                frame.p_OT = Eigen::Vector3d(rho * std::cos(angle), rho * std::sin(angle), zc_);
            }

        private:
            double zc_, sigma_, offsetRadius_;
        };

        /** \brief Along the face normals of a box, G x along the shorter (or the longer) side of the face. */
        class BoxFaceRule final : public ApproachRule
        {
        public:
            BoxFaceRule(std::string name, double weight, const Eigen::Vector3d &halfExtents, bool alongLongSide,
                        const ApproachOptions &options, double aperture)
              : ApproachRule(std::move(name), weight, spread::twoOpposingOne, false), halfExtents_(halfExtents)
            {
                for (int axis = 0; axis < 3; ++axis)
                    for (double sign : {1.0, -1.0})
                    {
                        const int j = (axis + 1) % 3, k = (axis + 2) % 3;
                        const bool jShorter = halfExtents[j] <= halfExtents[k];
                        Face f;
                        f.axis = axis;
                        f.sign = sign;
                        f.xAxis = (jShorter != alongLongSide) ? j : k;
                        f.yAxis = f.xAxis == j ? k : j;
                        if (2.0 * halfExtents[f.xAxis] > aperture)
                            continue;
                        f.xOffset = std::min(acrossOffsetLimit(2.0 * halfExtents[f.xAxis], 3, options),
                                             std::max(0.0, halfExtents[f.xAxis] - options.edgeMargin));
                        f.yOffset = std::max(0.0, halfExtents[f.yAxis] - options.edgeMargin);
                        // the fingers overlap the box over its depth or their length; a roll turns the face's
                        // other side into the closing direction
                        f.lever = std::min(2.0 * halfExtents[axis], options.hand->fingerLength);
                        f.rollSpan = 2.0 * halfExtents[f.yAxis];
                        faces_.push_back(f);
                        for (bool flipped : {false, true})
                            base_.push_back(frameFor(f, flipped));
                    }
            }

            void sample(ompl::RNG &rng, NominalFrame &frame) const override
            {
                const Face &f = faces_[rng.uniformInt(0, static_cast<int>(faces_.size()) - 1)];
                frame = frameFor(f, flip(rng));
                frame.p_OT[f.xAxis] = rng.uniformReal(-f.xOffset, f.xOffset);
                frame.p_OT[f.yAxis] = rng.uniformReal(-f.yOffset, f.yOffset);
            }

        private:
            struct Face
            {
                int axis, xAxis, yAxis;
                double sign, xOffset, yOffset, lever, rollSpan;
            };

            NominalFrame frameFor(const Face &f, bool flipped) const
            {
                Eigen::Vector3d p = Eigen::Vector3d::Zero();
                p[f.axis] = f.sign * halfExtents_[f.axis];
                const Eigen::Vector3d x = (flipped ? -1.0 : 1.0) * Eigen::Vector3d::Unit(f.xAxis);
                return {p, frameFromZX(-f.sign * Eigen::Vector3d::Unit(f.axis), x), 2.0 * halfExtents_[f.xAxis],
                        f.lever, f.rollSpan, 3};
            }

            Eigen::Vector3d halfExtents_;
            std::vector<Face> faces_;
        };

        /** \brief Along the principal axes of an ellipsoid, G x along the shorter other axis. */
        class EllipsoidAxesRule final : public ApproachRule
        {
        public:
            EllipsoidAxesRule(std::string name, double weight, std::shared_ptr<const EllipsoidPrimitive> ellipsoid,
                              const ApproachOptions &options, double aperture)
              : ApproachRule(std::move(name), weight, spread::twoOpposingOne, false)
              , ellipsoid_(std::move(ellipsoid))
              , maxOffset_(options.maxSurfaceOffset)
            {
                const Eigen::Vector3d &e = ellipsoid_->semiAxes();
                for (int axis = 0; axis < 3; ++axis)
                    for (double sign : {1.0, -1.0})
                    {
                        const int xAxis = shorterOtherAxis(e, axis), yAxis = 3 - axis - xAxis;
                        if (2.0 * e[xAxis] > aperture)
                            continue;
                        for (bool flipped : {false, true})
                        {
                            Eigen::Vector3d p = Eigen::Vector3d::Zero();
                            p[axis] = sign * e[axis];
                            // the section is inside the 2 e[x] by 2 e[y] rectangle: rolled like a box face
                            base_.push_back({p,
                                             frameFromZX(-sign * Eigen::Vector3d::Unit(axis),
                                                         (flipped ? -1.0 : 1.0) * Eigen::Vector3d::Unit(xAxis)),
                                             2.0 * e[xAxis], e[axis], 2.0 * e[yAxis], 3});
                            acrossOffsets_.push_back(acrossOffsetLimit(2.0 * e[xAxis], 3, options));
                        }
                    }
            }

            void sample(ompl::RNG &rng, NominalFrame &frame) const override
            {
                const int i = rng.uniformInt(0, static_cast<int>(base_.size()) - 1);
                const NominalFrame &nominal = base_[i];
                const double dx = rng.uniformReal(-acrossOffsets_[i], acrossOffsets_[i]);
                const double dy = rng.uniformReal(-maxOffset_, maxOffset_);
                // slide in the tangent plane, then project back onto the surface (the tangent plane lies outside)
                Eigen::Vector3d n;
                frame = nominal;
                frame.p_OT = ellipsoid_->closestSurfacePoint(
                    nominal.p_OT + dx * nominal.R_OG.col(0) + dy * nominal.R_OG.col(1), &n);
                frame.R_OG = frameFromZX(-n, nominal.R_OG.col(0));
            }

        private:
            std::shared_ptr<const EllipsoidPrimitive> ellipsoid_;
            double maxOffset_;
            std::vector<double> acrossOffsets_;  ///< per base frame
        };

        /** \brief Against the outward normal at ellipsoid surface points. */
        class EllipsoidNormalsRule final : public ApproachRule
        {
        public:
            EllipsoidNormalsRule(std::string name, double weight, std::shared_ptr<const EllipsoidPrimitive> ellipsoid,
                                 const std::vector<Eigen::Vector3d> &dirs, double aperture)
              : ApproachRule(std::move(name), weight, spread::twoOpposingOne, false)
              , ellipsoid_(std::move(ellipsoid))
              , maxAperture_(aperture)
            {
                const Eigen::Vector3d e2 = ellipsoid_->semiAxes().cwiseProduct(ellipsoid_->semiAxes());
                for (const auto &d : dirs)
                {
                    if (d.cwiseAbs().maxCoeff() > 1.0 - 1e-12)
                        continue;  // principal axes: the other rule
                    // the surface point whose outward normal is d
                    const Eigen::Vector3d p = e2.cwiseProduct(d) / std::sqrt(e2.dot(d.cwiseProduct(d)));
                    NominalFrame frame;
                    if (frameFor(p, d, false, frame))
                    {
                        base_.push_back(frame);
                        frameFor(p, d, true, frame);
                        base_.push_back(frame);
                    }
                }
            }

            void sample(ompl::RNG &rng, NominalFrame &frame) const override
            {
                for (int attempt = 0; attempt < 64; ++attempt)
                {
                    Eigen::Vector3d n;
                    const Eigen::Vector3d p = ellipsoid_->sampleSurface(rng, &n);
                    if (frameFor(p, n, flip(rng), frame))
                        return;
                }
                frame = base_[rng.uniformInt(0, static_cast<int>(base_.size()) - 1)];
            }

        private:
            /* G x: tangent projection of the shorter of the two axes least aligned with the normal. */
            bool frameFor(const Eigen::Vector3d &p, const Eigen::Vector3d &n, bool flipped, NominalFrame &frame) const
            {
                int axis = 0;
                for (int i = 1; i < 3; ++i)
                    if (std::abs(n[i]) > std::abs(n[axis]))
                        axis = i;
                const Eigen::Vector3d &e = ellipsoid_->semiAxes();
                const int xAxis = shorterOtherAxis(e, axis);
                const Eigen::Matrix3d R = frameFromZX(-n, (flipped ? -1.0 : 1.0) * Eigen::Vector3d::Unit(xAxis));
                // the ellipsoid's extent across G x about the approach line (which misses the centre off the
                // axes): its support function along +-x, seen from p
                const Eigen::Vector3d x = R.col(0), y = R.col(1);
                const double width = 2.0 * (e.cwiseProduct(x).norm() + std::abs(p.dot(x)));
                if (width > maxAperture_)
                    return false;
                frame.p_OT = p;
                frame.R_OG = R;
                frame.width = width;
                frame.lever = std::max(p.dot(n), 1e-3);
                frame.rollSpan = 2.0 * e.cwiseProduct(y).norm();
                frame.jitters = 2;  // the tilt and the roll (the width counts the target's offset from the centre)
                return true;
            }

            std::shared_ptr<const EllipsoidPrimitive> ellipsoid_;
            double maxAperture_;
        };
    }  // namespace detail

    void ApproachOptions::validate() const
    {
        if (!std::isfinite(standoff))
            throwError("ApproachOptions.standoff must be finite (< 0: from the hand), got ", standoff);
        checkFinite("standoffClearance", standoffClearance, 0.0, true);
        checkFinite("maxAperture", maxAperture, 0.0, true);
        checkFinite("fingerClearance", fingerClearance, 0.0, true);
        if (hand)
        {
            try
            {
                hand->validate();
            }
            catch (const Error &e)
            {
                throwError("ApproachOptions.hand: ", e.what());
            }
        }
        if (directionCount != 6 && directionCount != 14 && directionCount != 26)
            throwError("ApproachOptions.directionCount must be 6, 14 or 26, got ", directionCount);
        if (sideAzimuths < 1 || sideAzimuths > 1000)
            throwError("ApproachOptions.sideAzimuths must be in [1, 1000], got ", sideAzimuths);
        if (sideLevels < 1 || sideLevels > 1000)
            throwError("ApproachOptions.sideLevels must be in [1, 1000], got ", sideLevels);
        checkFinite("edgeMargin", edgeMargin, 0.0, true);
        checkFinite("maxSurfaceOffset", maxSurfaceOffset, 0.0, true);
        checkFinite("maxTilt", maxTilt, 0.0, true);
        if (maxTilt >= 0.5 * kPi)
            throwError("ApproachOptions.maxTilt must be < pi/2, got ", maxTilt);
        checkFinite("maxRoll", maxRoll, 0.0, true);
        if (maxRoll > kPi)
            throwError("ApproachOptions.maxRoll must be <= pi, got ", maxRoll);
        if (!(maxClosingTurn >= 0.0))
            throwError("ApproachOptions.maxClosingTurn must be >= 0 (rad; infinity: no limit), got ", maxClosingTurn);
        checkFinite("circlePreshapeWeight", circlePreshapeWeight, 0.0, true);
        checkFinite("capPinchWeight", capPinchWeight, 0.0, true);
        checkFinite("apexWeight", apexWeight, 0.0, true);
        for (std::size_t i = 0; i < ruleWeights.size(); ++i)
            if (!std::isfinite(ruleWeights[i]) || ruleWeights[i] < 0.0)
                throwError("ApproachOptions.ruleWeights[", i, "] must be finite and >= 0, got ", ruleWeights[i]);
    }

    ApproachOptions ApproachOptions::resolved() const
    {
        validate();
        ApproachOptions o = *this;
        if (!o.hand)
            o.hand = HandGeometry();
        if (o.standoff < 0.0)
            o.standoff = o.hand->fingertipReach + o.standoffClearance;
        return o;
    }

    ApproachRules::ApproachRules(PrimitivePtr primitive, ApproachOptions options)
      : primitive_(std::move(primitive)), options_(options.resolved())
    {
        if (!primitive_)
            throwError("ApproachRules: primitive is null");
        const ApproachOptions &o = options_;
        // widest object the open two-opposing-one fingers pass on both sides, and the circle preshape surrounds
        const double aperture = o.maxAperture > 0.0 ? o.maxAperture : o.hand->aperture;
        const double circleAperture = o.maxAperture > 0.0 ? o.maxAperture : o.hand->circleAperture;
        // the circle preshape closes on widths its fingers' closing planes all cut, up to its aperture
        auto circleFits = [&](double width) { return width >= o.hand->circleMinWidth && width <= circleAperture; };
        const std::vector<double> &d = primitive_->spec().dimensions;
        const std::vector<Eigen::Vector3d> dirs = directionSet(o.directionCount);
        using namespace detail;

        switch (primitive_->type())
        {
            case ShapeType::Sphere:
                rules_.push_back(std::make_shared<SphereDirectionsRule>("sphere_directions", 1.0, d[0], 0.0,
                                                                        circleFits(2.0 * d[0]), dirs));
                rules_.push_back(std::make_shared<SphereDirectionsRule>("sphere_two_opposing_one", 1.0, d[0], 0.0,
                                                                        2.0 * d[0] <= aperture, dirs,
                                                                        spread::twoOpposingOne));
                break;
            case ShapeType::Ellipsoid:
            {
                auto ellipsoid = std::dynamic_pointer_cast<const EllipsoidPrimitive>(primitive_);
                if (!ellipsoid)
                    throwError("ApproachRules: ellipsoid primitive is not an EllipsoidPrimitive");
                rules_.push_back(std::make_shared<EllipsoidAxesRule>("ellipsoid_principal_axes", 1.0, ellipsoid, o,
                                                                     aperture));
                rules_.push_back(std::make_shared<EllipsoidNormalsRule>("ellipsoid_surface_normals", 1.0, ellipsoid, dirs,
                                                                        aperture));
                break;
            }
            case ShapeType::Box:
            {
                const Eigen::Vector3d h(0.5 * d[0], 0.5 * d[1], 0.5 * d[2]);
                rules_.push_back(std::make_shared<BoxFaceRule>("box_face_short_side", 1.0, h, false, o, aperture));
                rules_.push_back(std::make_shared<BoxFaceRule>("box_face_long_side", 0.25, h, true, o, aperture));
                break;
            }
            case ShapeType::Capsule:
            {
                const double l = d[0], r = d[1];
                rules_.push_back(std::make_shared<RevolvedSideRule>("capsule_side", 2.0, -0.5 * l, 0.5 * l, r, r, 0.0,
                                                                    2.0 * r <= aperture ? 1.0 : -1.0, o.sideAzimuths,
                                                                    o.sideLevels, o.hand->pairHalfWidth));
                rules_.push_back(std::make_shared<SphereDirectionsRule>("capsule_ends", 1.0, r, 0.5 * l,
                                                                        circleFits(2.0 * r), dirs));
                break;
            }
            case ShapeType::Cylinder:
            case ShapeType::Cone:
            case ShapeType::TruncatedCone:
            {
                const ShapeType type = primitive_->type();
                const double h = d[0], rb = d[1];
                const double rt = type == ShapeType::Cylinder ? d[1] : (type == ShapeType::Cone ? 0.0 : d[2]);
                const std::string prefix = shapeTypeName(type);
                // admissible fraction of the generatrix: edge margins and the local width (the fingers on the
                // approach tilted by the half-angle straddle radius / cos^2 of it, see RevolvedSideRule)
                const double slant = std::hypot(h, rb - rt);
                const double margin = std::min(0.5, o.edgeMargin / slant);
                double tLo = margin, tHi = 1.0 - margin;
                // (the radius at the lower edge of the fingers' band)
                const double half =
                    0.5 * aperture * (h / slant) * (h / slant) - o.hand->pairHalfWidth * std::abs(rb - rt) / slant;
                if (rt == rb)
                {
                    if (rb > half)
                        tHi = -1.0;
                }
                else if (rt < rb)
                    tLo = std::max(tLo, (rb - half) / (rb - rt));
                else
                    tHi = std::min(tHi, (half - rb) / (rt - rb));
                rules_.push_back(std::make_shared<RevolvedSideRule>(prefix + "_side", 2.0, -0.5 * h, 0.5 * h, rb, rt,
                                                                    tLo, tHi, o.sideAzimuths, o.sideLevels,
                                                                    o.hand->pairHalfWidth));
                auto capOffset = [&](double radius)
                { return std::min(o.maxSurfaceOffset, std::max(0.0, radius - o.edgeMargin)); };
                rules_.push_back(std::make_shared<CapRule>(prefix + (type == ShapeType::Cone ? "_base" : "_bottom_cap"),
                                                           0.5, -0.5 * h, -1.0, capOffset(rb),
                                                           circleFits(2.0 * rb)));
                if (rt > 0.0)
                    rules_.push_back(std::make_shared<CapRule>(prefix + "_top_cap", 0.5, 0.5 * h, 1.0, capOffset(rt),
                                                               circleFits(2.0 * rt)));
                else
                    rules_.push_back(std::make_shared<CapRule>(prefix + "_apex", 0.5, 0.5 * h, 1.0, 0.0, true));
                if (type == ShapeType::Cylinder)
                {
                    // the caps with the two-opposing-one preshape as well: the fingers close on the vertical
                    // side next to the cap, F1/F2 opposite F3 (centred, so no finger arrives first), the palm
                    // on the cap; for a standing can the top grasp that needs no circle preshape
                    // (the fingers straddle the cap's diameter; they close on the side within about a radius of
                    // the cap, and below that a finger meeting the side only ends the slide a little earlier)
                    const double w = 2.0 * rb, lever = std::min(rb, o.hand->fingerLength);
                    const double pinchOffset = std::min(capOffset(rb), acrossOffsetLimit(w, 2, o));
                    rules_.push_back(std::make_shared<CapRule>(prefix + "_bottom_cap_pinch", o.capPinchWeight,
                                                               -0.5 * h, -1.0, pinchOffset, w <= aperture,
                                                               spread::twoOpposingOne, w, lever));
                    rules_.push_back(std::make_shared<CapRule>(prefix + "_top_cap_pinch", o.capPinchWeight, 0.5 * h,
                                                               1.0, pinchOffset, w <= aperture, spread::twoOpposingOne,
                                                               w, lever));
                }
                break;
            }
            case ShapeType::ConvexPolyhedron:
            {
                auto polyhedron = std::dynamic_pointer_cast<const ConvexPolyhedronPrimitive>(primitive_);
                if (!polyhedron)
                    throwError("ApproachRules: convex polyhedron primitive is not a ConvexPolyhedronPrimitive");
                addPolyhedronRules(rules_, polyhedron, o, aperture, circleAperture);
                break;
            }
        }
        if (rules_.empty())
            throwError("ApproachRules: unsupported shape type ", static_cast<int>(primitive_->type()));

        if (!o.ruleWeights.empty() && o.ruleWeights.size() != rules_.size())
            throwError("ApproachOptions.ruleWeights: ", shapeTypeName(primitive_->type()), " has ", rules_.size(),
                       " rules, got ", o.ruleWeights.size(), " weights");

        // the rule onto the narrow end of a tapered solid (apex, or the truncated cone's narrower cap), if any
        int narrowEnd = -1;
        if (primitive_->type() == ShapeType::Cone)
            narrowEnd = 2;
        else if (primitive_->type() == ShapeType::TruncatedCone && d[2] != d[1])
            narrowEnd = d[2] < d[1] ? 2 : 1;
        bool anyFeasible = false, twoOpposingOneFeasible = false;
        for (const auto &rule : rules_)
            twoOpposingOneFeasible = twoOpposingOneFeasible || (rule->feasible() && rule->spread() == spread::twoOpposingOne);
        for (std::size_t i = 0; i < rules_.size(); ++i)
        {
            const ApproachRule &rule = *rules_[i];
            ApproachRuleInfo info;
            info.name = rule.name();
            info.weight = o.ruleWeights.empty() ? rule.defaultWeight() : o.ruleWeights[i];
            if (o.ruleWeights.empty() && twoOpposingOneFeasible && rule.spread() == spread::circle)
                info.weight *= o.circlePreshapeWeight;
            if (o.ruleWeights.empty() && twoOpposingOneFeasible && static_cast<int>(i) == narrowEnd)
                info.weight *= o.apexWeight;
            info.spread = rule.spread();
            info.anyRoll = rule.anyRoll();
            info.feasible = rule.feasible();
            info.candidateCount = rule.baseFrames().size();
            anyFeasible = anyFeasible || info.feasible;
            if (info.feasible)
                totalWeight_ += info.weight;
            cumulativeWeights_.push_back(totalWeight_);
            for (const NominalFrame &f : rule.baseFrames())
            {
                ApproachCandidate c;
                c.X_OG.linear() = f.R_OG;
                c.X_OG.translation() = f.p_OT - o.standoff * f.R_OG.col(2);
                c.spread = rule.spread();
                c.standoff = o.standoff;
                c.rule = static_cast<int>(i);
                c.width = f.width;
                candidates_.push_back(c);
            }
            infos_.push_back(std::move(info));
        }
        if (anyFeasible && totalWeight_ <= 0.0)
            throwError("ApproachOptions.ruleWeights: every feasible rule of the ", shapeTypeName(primitive_->type()),
                       " has weight 0");
    }

    ApproachCandidate ApproachRules::sample(ompl::RNG &rng) const
    {
        ApproachCandidate c;
        c.standoff = options_.standoff;
        if (empty())
            return c;

        const double pick = rng.uniform01() * totalWeight_;
        std::size_t index = 0;
        while (index + 1 < rules_.size() && !(pick < cumulativeWeights_[index]))
            ++index;
        while (!infos_[index].feasible || infos_[index].weight <= 0.0)  // guard against rounding at the top end
            index = (index + rules_.size() - 1) % rules_.size();
        const detail::ApproachRule &rule = *rules_[index];

        detail::NominalFrame frame;
        rule.sample(rng, frame);

        // where the open spread-0 fingers straddle the object, the tilt and the roll keep their share of the
        // clearance (the rule's offset across, if it has one, keeps its own)
        double maxTilt = options_.maxTilt, maxRoll = options_.maxRoll;
        const double b = frame.width > 0.0 ? jitterBudget(frame.width, frame.jitters, options_) : -1.0;
        if (b >= 0.0)
        {
            maxTilt = std::min(maxTilt, std::atan2(b, std::max(frame.lever, 1e-6)));
            if (frame.rollSpan > 0.0)
            {
                // the rolled fingers see the object's section over their band |y| <= B: its extent across them is at
                // most w / cos(roll) + 2 B tan(roll), and at most w cos(roll) + l sin(roll) (the whole w x l section);
                // either must stay within w + 2 b: (w + 2 B sin) <= W cos, and hypot(w, l) cos(roll - atan2(l, w)) <= W
                const double w = frame.width, l = frame.rollSpan, K = 2.0 * options_.hand->pairHalfWidth;
                const double W = w + 2.0 * b;
                double limit = std::atan2(W, K) - std::asin(std::min(1.0, w / std::hypot(K, W)));
                if (std::isfinite(l))
                    limit = std::max(limit, std::atan2(l, w) - std::acos(std::min(1.0, W / std::hypot(w, l))));
                maxRoll = std::min(maxRoll, std::max(0.0, limit));
            }
        }

        // tilt: uniform over the spherical cap of half-angle maxTilt around the nominal approach axis
        const double cosTilt = 1.0 - rng.uniform01() * (1.0 - std::cos(maxTilt));
        double tilt = std::acos(std::min(1.0, std::max(-1.0, cosTilt)));
        const double tiltAxisAngle = rng.uniformReal(0.0, kTwoPi);
        Eigen::Vector3d tiltAxis =
            std::cos(tiltAxisAngle) * frame.R_OG.col(0) + std::sin(tiltAxisAngle) * frame.R_OG.col(1);
        // the closing turn: the tilt's part about G y and the roll turn G x; half of maxClosingTurn each
        const bool turnLimited = !rule.anyRoll() && std::isfinite(options_.maxClosingTurn);
        if (turnLimited)
        {
            const double aboutX = tilt * std::cos(tiltAxisAngle);
            const double aboutY = std::clamp(tilt * std::sin(tiltAxisAngle), -0.5 * options_.maxClosingTurn,
                                              0.5 * options_.maxClosingTurn);
            tilt = std::hypot(aboutX, aboutY);
            if (tilt > 0.0)
                tiltAxis = (aboutX * frame.R_OG.col(0) + aboutY * frame.R_OG.col(1)) / tilt;
            maxRoll = std::min(maxRoll, 0.5 * options_.maxClosingTurn);
        }
        Eigen::Matrix3d R = Eigen::AngleAxisd(tilt, tiltAxis).toRotationMatrix() * frame.R_OG;

        const double roll =
            rule.anyRoll() ? rng.uniformReal(-kPi, kPi) : rng.uniformReal(-maxRoll, maxRoll);
        R = R * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();

        c.X_OG.linear() = R;
        c.X_OG.translation() = frame.p_OT - options_.standoff * R.col(2);
        c.spread = rule.spread();
        c.rule = static_cast<int>(index);
        c.width = frame.width;
        return c;
    }
}  // namespace ompl_grasp
