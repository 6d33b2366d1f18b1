/* ompl_grasp: pluggable grasp scorers (epsilon, LP margin, Harada). */
#ifndef OMPL_GRASP_VALIDITY_GRASP_SCORER_H
#define OMPL_GRASP_VALIDITY_GRASP_SCORER_H

#include <memory>
#include <string>
#include <vector>

#include <ompl/util/ClassForward.h>

#include "ompl_grasp/validity/grasp_quality.h"

namespace ompl_grasp
{
    /** \brief What a scorer sees of a grasp: contacts (world frame, inward normals), the object's centre of
        mass and torque scale, and (optional) the hand Jacobian for LP3. */
    struct GraspContacts
    {
        const std::vector<Contact> &contacts;
        Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< p_WCm (m)
        double torqueScale = 1.0;                          ///< characteristic length (m)
        const Eigen::MatrixXd *handJacobian = nullptr;
    };

    OMPL_CLASS_FORWARD(GraspScorer);

    /** \brief Scores a grasp: larger is better, 0 means "not a force-closure grasp". Implementations are
        const and thread-safe (per-thread workspaces). */
    class GraspScorer
    {
    public:
        virtual ~GraspScorer() = default;
        virtual std::string name() const = 0;
        virtual double score(const GraspContacts &grasp) const = 0;
    };

    /** \brief Ferrari-Canny epsilon (epsilonQuality, 8 cone edges). */
    class EpsilonScorer : public GraspScorer
    {
    public:
        explicit EpsilonScorer(int coneEdges = 8) : coneEdges_(coneEdges)
        {
        }
        std::string name() const override
        {
            return "epsilon";
        }
        double score(const GraspContacts &grasp) const override;

    private:
        int coneEdges_;
    };

    /** \brief LP2 margin d* of checkForceClosure when force closure holds (LP3 included when the hand
        Jacobian is given), else 0. */
    class ForceClosureScorer : public GraspScorer
    {
    public:
        explicit ForceClosureScorer(ForceClosureOptions options = {}) : options_(options)
        {
        }
        std::string name() const override
        {
            return "lp";
        }
        double score(const GraspContacts &grasp) const override;

    private:
        ForceClosureOptions options_;
    };

    /** \brief Harada ellipsoid quality (haradaQuality). */
    class HaradaScorer : public GraspScorer
    {
    public:
        std::string name() const override
        {
            return "harada";
        }
        double score(const GraspContacts &grasp) const override;
    };

    /** \brief Scorer by name: "epsilon", "lp" or "harada"; throws Error naming the choices otherwise. */
    GraspScorerPtr createGraspScorer(const std::string &name);
}  // namespace ompl_grasp

#endif
