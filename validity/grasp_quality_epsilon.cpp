/* ompl_grasp: Ferrari-Canny epsilon quality: fast expanding-polytope path and qhull reference path. */
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include <Eigen/Core>

extern "C"
{
#include <libqhull_r/qhull_ra.h>
}

#include "ompl_grasp/Error.h"
#include "ompl_grasp/validity/detail/grasp_quality_detail.h"
#include "ompl_grasp/validity/grasp_quality.h"

namespace ompl_grasp
{
    namespace
    {
        using detail::HullFacet;
        using detail::Vector6d;

        /** Vertex indices are packed 16 bits each into the ridge keys. */
        constexpr std::size_t kMaxFastWrenches = 65535;

        enum class FastStatus
        {
            Done,
            Fallback
        };

        /** Orient (normal, offset) away from \a interior and store it in \a facet. */
        void storePlane(const Vector6d &normal, double offset, const Vector6d &interior, HullFacet &facet)
        {
            if (normal.dot(interior) > offset)
            {
                facet.normal = -normal;
                facet.offset = -offset;
            }
            else
            {
                facet.normal = normal;
                facet.offset = offset;
            }
        }

        /** Largest |normal . w_v - offset| over the facet's 6 vertices. */
        double planeResidual(const std::vector<Vector6d> &w, const int v[6], const Vector6d &normal, double offset)
        {
            double r = 0.0;
            for (int k = 0; k < 6; ++k)
                r = std::max(r, std::abs(normal.dot(w[v[k]]) - offset));
            return r;
        }

        /** Hyperplane through the 6 wrenches \a v (null vector of the 5 x 6 edge matrix by Gaussian elimination
            with complete pivoting), unit normal pointing away from \a interior. False if a pivot is below
            \a minPivot (affinely dependent vertices). */
        bool computePlane(const std::vector<Vector6d> &w, const int v[6], const Vector6d &interior, double minPivot,
                          HullFacet &facet)
        {
            double d[5][6];
            const Vector6d &p0 = w[v[0]];
            for (int k = 0; k < 5; ++k)
                for (int j = 0; j < 6; ++j)
                    d[k][j] = w[v[k + 1]](j) - p0(j);
            int perm[6] = {0, 1, 2, 3, 4, 5};
            for (int k = 0; k < 5; ++k)
            {
                int pr = k;
                int pc = k;
                double best = -1.0;
                for (int i = k; i < 5; ++i)
                    for (int j = k; j < 6; ++j)
                        if (std::abs(d[i][j]) > best)
                        {
                            best = std::abs(d[i][j]);
                            pr = i;
                            pc = j;
                        }
                if (!(best > minPivot))
                    return false;
                if (pr != k)
                    for (int j = 0; j < 6; ++j)
                        std::swap(d[k][j], d[pr][j]);
                if (pc != k)
                {
                    for (int i = 0; i < 5; ++i)
                        std::swap(d[i][k], d[i][pc]);
                    std::swap(perm[k], perm[pc]);
                }
                const double inv = 1.0 / d[k][k];
                for (int i = k + 1; i < 5; ++i)
                {
                    const double f = d[i][k] * inv;
                    if (f == 0.0)
                        continue;
                    for (int j = k + 1; j < 6; ++j)
                        d[i][j] -= f * d[k][j];
                }
            }
            double x[6];
            x[5] = 1.0;
            for (int k = 4; k >= 0; --k)
            {
                double sum = 0.0;
                for (int j = k + 1; j < 6; ++j)
                    sum += d[k][j] * x[j];
                x[k] = -sum / d[k][k];
            }
            Vector6d normal;
            for (int j = 0; j < 6; ++j)
                normal(perm[j]) = x[j];
            normal.normalize();
            double offset = 0.0;
            for (int k = 0; k < 6; ++k)
                offset += normal.dot(w[v[k]]);
            storePlane(normal, offset / 6.0, interior, facet);
            return true;
        }

        /** Sorting network for 5 ints (9 compare-exchanges). */
        inline void sort5(int *a)
        {
            auto cx = [a](int i, int j) {
                if (a[i] > a[j])
                    std::swap(a[i], a[j]);
            };
            cx(0, 1);
            cx(3, 4);
            cx(2, 4);
            cx(2, 3);
            cx(0, 3);
            cx(0, 2);
            cx(1, 4);
            cx(1, 3);
            cx(1, 2);
        }

        class FastHull
        {
        public:
            FastHull(GraspQualityWorkspace::Impl &ws, double scale)
              : ws_(ws)
              , w_(ws.wrenches)
              , visibleTol_(detail::kEpsilonVisibleTolerance * scale)
              , zeroTol_(detail::kEpsilonZeroTolerance * scale)
              , degenerateTol_(detail::kEpsilonDegenerateTolerance * scale)
              , pivotTol_(1e-13 * scale)
              , planeTol_(1e-13 * scale)
            {
            }

            FastStatus run(double &epsilon)
            {
                epsilon = 0.0;
                int simplex[7];
                if (!detail::selectInitialSimplex(w_, degenerateTol_, simplex, ws_.residuals))
                    return FastStatus::Done;  // affine dimension < 6: degenerate, epsilon = 0
                const std::size_t n = w_.size();
                interior_.setZero();
                for (int k = 0; k < 7; ++k)
                    interior_ += w_[simplex[k]];
                interior_ /= 7.0;
                ws_.facets.clear();
                ws_.freeFacets.clear();
                ws_.inHull.assign(n, 0);
                for (int k = 0; k < 7; ++k)
                    ws_.inHull[simplex[k]] = 1;
                // facet j omits simplex vertex j; its slot for vertex simplex[l] faces facet l
                for (int j = 0; j < 7; ++j)
                {
                    HullFacet f;
                    int slot = 0;
                    for (int l = 0; l < 7; ++l)
                    {
                        if (l == j)
                            continue;
                        f.vertices[slot] = simplex[l];
                        f.neighbors[slot] = l;
                        ++slot;
                    }
                    f.visitStamp = 0;
                    f.visible = false;
                    f.alive = true;
                    if (!computePlane(w_, f.vertices, interior_, pivotTol_, f))
                        return FastStatus::Fallback;
                    ws_.facets.push_back(f);
                }

                for (std::size_t iter = 0; iter <= n; ++iter)
                {
                    // facet whose plane is closest to (or most beyond) the origin
                    int best = -1;
                    double bestOffset = std::numeric_limits<double>::infinity();
                    for (std::size_t i = 0; i < ws_.facets.size(); ++i)
                    {
                        const HullFacet &f = ws_.facets[i];
                        if (f.alive && f.offset < bestOffset)
                        {
                            bestOffset = f.offset;
                            best = static_cast<int>(i);
                        }
                    }
                    const Vector6d u = ws_.facets[best].normal;
                    int support = 0;
                    double h = -std::numeric_limits<double>::infinity();
                    for (std::size_t i = 0; i < n; ++i)
                    {
                        const double v = u.dot(w_[i]);
                        if (v > h)
                        {
                            h = v;
                            support = static_cast<int>(i);
                        }
                    }
                    if (h <= zeroTol_)
                        return FastStatus::Done;  // every wrench has u . w <= 0: origin not strictly inside
                    if (h - bestOffset <= visibleTol_)
                    {
                        // P = conv(added wrenches) is inside the hull K and its nearest facet supports K
                        epsilon = bestOffset > zeroTol_ ? bestOffset : 0.0;
                        return FastStatus::Done;
                    }
                    if (ws_.inHull[support])
                        return FastStatus::Fallback;  // a hull vertex beyond its own hull: numerical trouble
                    if (!insert(support, best))
                        return FastStatus::Fallback;
                    ws_.inHull[support] = 1;
                }
                return FastStatus::Fallback;
            }

        private:
            double distance(int facet, int point) const
            {
                const HullFacet &f = ws_.facets[facet];
                return f.normal.dot(w_[point]) - f.offset;
            }

            int allocateFacet()
            {
                if (!ws_.freeFacets.empty())
                {
                    const int f = ws_.freeFacets.back();
                    ws_.freeFacets.pop_back();
                    return f;
                }
                ws_.facets.emplace_back();
                return static_cast<int>(ws_.facets.size()) - 1;
            }

            /** Plane of the new facet \a f = ridge + point. Its normal lies in the plane spanned by the normals
                a_V, a_N of the visible and hidden facets sharing the ridge (both are orthogonal to the ridge), and
                the combination d_V a_N - d_N a_V (d = the point's signed distances) is orthogonal to point - ridge:
                about 30 flops instead of an elimination. Falls back to computePlane() when the result does not
                pass through all 6 vertices to planeTol_ (nearly coplanar a_V, a_N or cancellation). */
            bool ridgePlane(const detail::HorizonRidge &ridge, int point, HullFacet &f) const
            {
                const HullFacet &v = ws_.facets[ridge.visibleFacet];
                const HullFacet &h = ws_.facets[ridge.hiddenFacet];
                Vector6d normal = v.pointDistance * h.normal - h.pointDistance * v.normal;
                const double len = normal.norm();
                if (len > 0.0)
                {
                    normal /= len;
                    const double offset = normal.dot(w_[point]);
                    if (planeResidual(w_, f.vertices, normal, offset) <= planeTol_)
                    {
                        storePlane(normal, offset, interior_, f);
                        return true;
                    }
                }
                return computePlane(w_, f.vertices, interior_, pivotTol_, f);
            }

            /** Beneath-beyond insertion of wrench \a point, visible from facet \a start. */
            bool insert(int point, int start)
            {
                std::vector<HullFacet> &facets = ws_.facets;
                const std::uint64_t stamp = ++ws_.stamp;
                ws_.visibleFacets.clear();
                ws_.horizon.clear();
                ws_.stack.clear();
                facets[start].visitStamp = stamp;
                facets[start].visible = true;
                facets[start].pointDistance = distance(start, point);
                ws_.stack.push_back(start);
                while (!ws_.stack.empty())
                {
                    const int f = ws_.stack.back();
                    ws_.stack.pop_back();
                    ws_.visibleFacets.push_back(f);
                    for (int k = 0; k < 6; ++k)
                    {
                        const int nb = facets[f].neighbors[k];
                        HullFacet &g = facets[nb];
                        if (g.visitStamp != stamp)
                        {
                            g.visitStamp = stamp;
                            g.pointDistance = distance(nb, point);
                            g.visible = g.pointDistance > visibleTol_;
                            if (g.visible)
                                ws_.stack.push_back(nb);
                        }
                        if (!g.visible)
                            ws_.horizon.push_back({f, k, nb});
                    }
                }

                // one new facet per horizon ridge: the ridge's 5 vertices (sorted) in slots 0..4, the point in
                // slot 5 facing the hidden facet; new facets are paired across the ridges that contain the point
                // by the 4 other vertices, in a stamped hash table sized >= 4 x the key count
                ws_.newFacets.clear();
                std::size_t tableSize = ws_.keys.size();
                while (tableSize < 20 * ws_.horizon.size())
                    tableSize *= 2;
                if (tableSize != ws_.keys.size())
                    ws_.keys.assign(tableSize, detail::RidgeKey{0, 0, 0, 0, false});
                const std::size_t mask = tableSize - 1;
                std::size_t unpaired = 0;
                for (const detail::HorizonRidge &ridge : ws_.horizon)
                {
                    const int nf = allocateFacet();
                    HullFacet &f = facets[nf];
                    const HullFacet &old = facets[ridge.visibleFacet];
                    int slot = 0;
                    for (int k = 0; k < 6; ++k)
                        if (k != ridge.slot)
                            f.vertices[slot++] = old.vertices[k];
                    sort5(f.vertices);
                    f.vertices[5] = point;
                    f.neighbors[5] = ridge.hiddenFacet;
                    f.visitStamp = 0;
                    f.visible = false;
                    f.alive = true;
                    HullFacet &hidden = facets[ridge.hiddenFacet];
                    bool linked = false;
                    for (int k = 0; k < 6; ++k)
                    {
                        if (hidden.neighbors[k] == ridge.visibleFacet)
                        {
                            hidden.neighbors[k] = nf;
                            linked = true;
                            break;
                        }
                    }
                    if (!linked || !ridgePlane(ridge, point, f))
                        return false;
                    ws_.newFacets.push_back(nf);
                    // the ridge opposite slot k (< 5) is the point plus the other 4 (sorted) ridge vertices
                    std::uint64_t packed[5];
                    for (int k = 0; k < 5; ++k)
                    {
                        std::uint64_t key = 0;
                        for (int l = 0; l < 5; ++l)
                            if (l != k)
                                key = (key << 16) | static_cast<std::uint64_t>(f.vertices[l]);
                        packed[k] = key;
                    }
                    for (int k = 0; k < 5; ++k)
                    {
                        const std::uint64_t key = packed[k];
                        std::size_t pos = static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ULL) >> 40) & mask;
                        while (true)
                        {
                            detail::RidgeKey &e = ws_.keys[pos];
                            if (e.stamp != stamp)
                            {
                                e = detail::RidgeKey{key, nf, k, stamp, false};
                                ++unpaired;
                                break;
                            }
                            if (e.key == key)
                            {
                                if (e.paired)
                                    return false;  // a third facet on one ridge: not a manifold horizon
                                e.paired = true;
                                --unpaired;
                                f.neighbors[k] = e.facet;
                                facets[e.facet].neighbors[e.slot] = nf;
                                break;
                            }
                            pos = (pos + 1) & mask;
                        }
                    }
                }
                if (unpaired != 0)
                    return false;  // the horizon is not a closed 4-manifold
                for (const int f : ws_.visibleFacets)
                {
                    facets[f].alive = false;
                    ws_.freeFacets.push_back(f);
                }
                return true;
            }

            GraspQualityWorkspace::Impl &ws_;
            const std::vector<Vector6d> &w_;
            const double visibleTol_;
            const double zeroTol_;
            const double degenerateTol_;
            const double pivotTol_;
            const double planeTol_;
            Vector6d interior_;
        };

        FILE *quietFile()
        {
            static FILE *const f = std::fopen("/dev/null", "w");
            return f != nullptr ? f : stderr;
        }

        /** Min over qhull facets of the origin's distance to the facet plane; false if qhull failed. */
        bool runQhull(std::vector<double> &points, int count, const char *options, double &minDistance)
        {
            qhT qhStorage;
            qhT *qh = &qhStorage;
            QHULL_LIB_CHECK
            char command[64];
            std::snprintf(command, sizeof(command), "%s", options);
            FILE *err = quietFile();
            qh_zero(qh, err);
            const int exitCode = qh_new_qhull(qh, 6, count, points.data(), False, command, nullptr, err);
            if (exitCode == 0)
            {
                minDistance = std::numeric_limits<double>::infinity();
                facetT *facet;
                FORALLfacets
                {
                    // qhull's plane: normal . x + offset = 0, outward normal; the origin is inside by -offset
                    minDistance = std::min(minDistance, -facet->offset);
                }
            }
            qh_freeqhull(qh, !qh_ALL);
            int curLong = 0;
            int totLong = 0;
            qh_memfreeshort(qh, &curLong, &totLong);
            return exitCode == 0;
        }

        /** Validate, build wrenches into \a ws; returns false (epsilon = 0) for fewer than 2 contacts. */
        bool prepareWrenches(const char *fn, const std::vector<Contact> &contacts, const Eigen::Vector3d &center,
                             double torqueScale, int coneEdges, GraspQualityWorkspace::Impl &ws)
        {
            detail::prepareContacts(contacts, fn, ws.frames);
            detail::checkCenter(center, fn, "center");
            detail::checkTorqueScale(torqueScale, fn);
            detail::checkConeEdges(coneEdges, fn);
            if (contacts.size() < 2)
                return false;
            detail::buildEdgeWrenches(ws.frames, center, torqueScale, coneEdges, ws.wrenches);
            return true;
        }

        double qhullPath(GraspQualityWorkspace::Impl &ws, const std::vector<Contact> &contacts)
        {
            const double scale = detail::maxNorm(ws.wrenches);
            int simplex[7];
            if (!detail::selectInitialSimplex(ws.wrenches, detail::kEpsilonDegenerateTolerance * scale, simplex,
                                              ws.residuals))
                return 0.0;
            return detail::epsilonFromQhull(ws.wrenches, scale, contacts);
        }
    }  // namespace

    namespace detail
    {
        double epsilonFromQhull(const std::vector<Vector6d> &w, double maxNorm, const std::vector<Contact> &contacts)
        {
            std::vector<double> points(6 * w.size());
            for (std::size_t i = 0; i < w.size(); ++i)
                for (int k = 0; k < 6; ++k)
                    points[6 * i + k] = w[i](k);
            const int count = static_cast<int>(w.size());
            double minDistance = 0.0;
            if (!runQhull(points, count, "qhull", minDistance) && !runQhull(points, count, "qhull QJ", minDistance))
            {
                std::ostringstream os;
                os.precision(17);
                os << "epsilonQualityQhull: qhull failed (options \"qhull\" and \"qhull QJ\") on " << w.size()
                   << " wrenches; ";
                describeContacts(os, contacts);
                throw Error(os.str());
            }
            return minDistance > kEpsilonZeroTolerance * maxNorm ? minDistance : 0.0;
        }
    }  // namespace detail

    double epsilonQuality(const std::vector<Contact> &contacts, const Eigen::Vector3d &center, double torqueScale,
                          int coneEdges)
    {
        return epsilonQuality(contacts, center, torqueScale, coneEdges, detail::threadWorkspace());
    }

    double epsilonQuality(const std::vector<Contact> &contacts, const Eigen::Vector3d &center, double torqueScale,
                          int coneEdges, GraspQualityWorkspace &workspace)
    {
        GraspQualityWorkspace::Impl &ws = workspace.impl();
        if (!prepareWrenches("epsilonQuality", contacts, center, torqueScale, coneEdges, ws))
            return 0.0;
        if (ws.wrenches.size() <= kMaxFastWrenches)
        {
            double epsilon = 0.0;
            FastHull hull(ws, detail::maxNorm(ws.wrenches));
            if (hull.run(epsilon) == FastStatus::Done)
                return epsilon;
        }
        ++ws.epsilonFallbacks;
        return qhullPath(ws, contacts);
    }

    double epsilonQualityQhull(const std::vector<Contact> &contacts, const Eigen::Vector3d &center,
                               double torqueScale, int coneEdges)
    {
        GraspQualityWorkspace::Impl &ws = detail::threadWorkspace().impl();
        if (!prepareWrenches("epsilonQualityQhull", contacts, center, torqueScale, coneEdges, ws))
            return 0.0;
        return qhullPath(ws, contacts);
    }
}  // namespace ompl_grasp
