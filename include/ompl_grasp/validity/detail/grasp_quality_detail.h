/* ompl_grasp: internals shared by the grasp-quality implementation files (not public API). */
#ifndef OMPL_GRASP_VALIDITY_DETAIL_GRASP_QUALITY_DETAIL_H
#define OMPL_GRASP_VALIDITY_DETAIL_GRASP_QUALITY_DETAIL_H

#include <cstddef>
#include <cstdint>
#include <memory>
#include <ostream>
#include <vector>

#include <Eigen/Core>

#include "ompl_grasp/validity/grasp_quality.h"

class ClpSimplex;

namespace ompl_grasp
{
    namespace detail
    {
        using Vector6d = Eigen::Matrix<double, 6, 1>;

        /** \brief A validated contact: p (m), orthonormal right-handed frame (n, t, o), mu. */
        struct ContactFrameData
        {
            Eigen::Vector3d p;
            Eigen::Vector3d n;
            Eigen::Vector3d t;
            Eigen::Vector3d o;
            double mu;
        };

        /** \brief Validate \a contacts (messages start with \a function) and write their frames to \a out
            (resized; no allocation once its capacity suffices). */
        void prepareContacts(const std::vector<Contact> &contacts, const char *function,
                             std::vector<ContactFrameData> &out);

        /** \brief Throw unless every component of \a center is finite. */
        void checkCenter(const Eigen::Vector3d &center, const char *function, const char *field);

        /** \brief Throw unless \a torqueScale is finite and > 0. */
        void checkTorqueScale(double torqueScale, const char *function);

        /** \brief Throw unless coneEdges >= 3. */
        void checkConeEdges(int coneEdges, const char *function);

        /** \brief GraspIt cone-edge wrenches (f_ik; (p_i - c) x f_ik / L), contact-major, into \a out. */
        void buildEdgeWrenches(const std::vector<ContactFrameData> &frames, const Eigen::Vector3d &center,
                               double torqueScale, int coneEdges, std::vector<Vector6d> &out);

        /** \brief G in LP variables (per contact f_n, f_t, f_o[, m_n / L]; torsion column (0; n)), 6 x m
            column-major into \a out (6 m doubles). */
        void writeGraspMatrixLp(const std::vector<ContactFrameData> &frames, const Eigen::Vector3d &center,
                                double torqueScale, bool soft, double *out);

        /** \brief max_i |w_i| (0 for an empty set). */
        double maxNorm(const std::vector<Vector6d> &w);

        /** \brief Greedy maximal simplex: picks 7 affinely independent points of \a w into \a simplex, each
            at distance > \a tolerance from the affine hull of the earlier ones. Returns false (degenerate
            set, affine dimension < 6) if that is impossible. \a scratch holds residuals (no allocation once
            its capacity suffices). */
        bool selectInitialSimplex(const std::vector<Vector6d> &w, double tolerance, int simplex[7],
                                  std::vector<Vector6d> &scratch);

        /** \brief Relative tolerance of the degenerate-set test shared by both epsilon paths. */
        constexpr double kEpsilonDegenerateTolerance = 1e-9;
        /** \brief Epsilon values <= this * max|w| are reported as 0 (both epsilon paths). */
        constexpr double kEpsilonZeroTolerance = 1e-9;
        /** \brief Visibility tolerance of the fast hull (relative to max|w|). */
        constexpr double kEpsilonVisibleTolerance = 1e-10;

        /** \brief Deleter of the workspace's Clp model (defined with the LP code). */
        void destroyClp(ClpSimplex *clp);

        /** \brief Print every contact at 17 digits (for breakdown messages). */
        void describeContacts(std::ostream &os, const std::vector<Contact> &contacts);

        /** \brief qhull reference path on prepared wrenches (degenerate test already passed). */
        double epsilonFromQhull(const std::vector<Vector6d> &w, double maxNorm,
                                const std::vector<Contact> &contacts);

        /** \brief One simplicial facet of the fast hull: plane normal . x = offset (normal unit, pointing
            out), vertices[k] is opposite neighbors[k] (the facet across the ridge without vertices[k]). */
        struct HullFacet
        {
            Vector6d normal;
            double offset;
            double pointDistance;  ///< signed distance of the point being inserted (valid for this visitStamp)
            int vertices[6];
            int neighbors[6];
            std::uint64_t visitStamp;  ///< 64-bit: never wraps
            bool visible;
            bool alive;
        };

        /** \brief A ridge on the horizon: the visible facet's slot it came from and the hidden neighbour. */
        struct HorizonRidge
        {
            int visibleFacet;
            int slot;
            int hiddenFacet;
        };

        /** \brief Open-addressing table entry pairing the new facets built around the horizon by the 4 vertices
            (packed key) of the ridge they share besides the new point; valid only for the current stamp. */
        struct RidgeKey
        {
            std::uint64_t key;
            int facet;
            int slot;
            std::uint64_t stamp;
            bool paired;
        };
    }  // namespace detail

    /** \brief All scratch buffers of GraspQualityWorkspace. */
    struct GraspQualityWorkspace::Impl
    {
        Impl();
        ~Impl();

        std::vector<detail::ContactFrameData> frames;

        // grasp matrix in LP variables (6 x m, column-major) and LP arrays (Clp column-ordered format)
        std::vector<double> gLp;
        std::vector<double> faceRows;  // per contact: faces x components, row-major
        std::vector<int> colStart;
        std::vector<int> rowIndex;
        std::vector<double> values;
        std::vector<double> colLower, colUpper, objective, rowLower, rowUpper;
        std::unique_ptr<ClpSimplex, void (*)(ClpSimplex *)> clp;
        int clpRows = 0;     // largest LP the current Clp model was created for
        int clpColumns = 0;

        // epsilon
        std::vector<detail::Vector6d> wrenches;
        std::vector<detail::Vector6d> residuals;
        std::vector<detail::HullFacet> facets;
        std::vector<int> freeFacets;
        std::vector<int> stack;
        std::vector<int> visibleFacets;
        std::vector<detail::HorizonRidge> horizon;
        std::vector<int> newFacets;
        std::vector<detail::RidgeKey> keys;  // hash table, size a power of 2
        std::vector<char> inHull;
        std::uint64_t stamp = 0;  // insertion counter for visit marks and the ridge table
        std::size_t epsilonFallbacks = 0;
    };

    namespace detail
    {
        /** \brief The thread_local workspace used by the overloads without one. */
        GraspQualityWorkspace &threadWorkspace();
    }  // namespace detail
}  // namespace ompl_grasp

#endif
