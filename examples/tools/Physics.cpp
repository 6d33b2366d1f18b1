#include "tools/Physics.h"

#include <iomanip>
#include <sstream>


#ifdef OMPL_GRASP_HAVE_PHYSICS
#include <ompl_grasp/validity/PhysicsValidation.h>
#endif

namespace ompl_grasp
{
    namespace tools
    {
        bool physicsAvailable()
        {
#ifdef OMPL_GRASP_HAVE_PHYSICS
            return true;
#else
            return false;
#endif
        }

        std::string physicsUnavailableMessage()
        {
            return "--validate-physics: built without MuJoCo (OMPL_GRASP_WITH_MUJOCO=OFF)";
        }

        PhysicsCheck checkPhysics(const GraspProblem &problem, const GraspResult &grasp)
        {
            if (!physicsAvailable())
                throwError(physicsUnavailableMessage());
            if (!grasp.valid)
                throwError("--validate-physics: no valid grasp to validate",
                           grasp.reason.empty() ? "" : " (" + grasp.reason + ")");
            PhysicsCheck out;
#ifdef OMPL_GRASP_HAVE_PHYSICS
            const PostGraspMotion post = problem.postGraspMotion(grasp);
            PhysicsMotion motion;
            if (post.ok)
                motion.postGrasp = {{"lift", post.lift}, {"retreat", post.retreat}, {"raise", post.raise}};
            const PhysicsResult r =
                validateGraspPhysics(*problem.robotModel(), problem.scene().objects, problem.config().target,
                                     grasp.preGraspState, grasp.graspState, grasp.preshape, grasp.handJoints, motion);
            out.pass = r.pass;
            out.lifted = r.lifted;
            out.drift = r.drift;
            out.reason = r.reason;
            out.outcome = toString(r.outcome);
            out.simulatedTime = r.simulatedTime;
            out.replayedPostGrasp = post.ok && r.postGraspRuns > 0;
            out.shakeAxis = r.shakeAxis;
            out.shakeAmplitude = r.shakeAmplitude;
            out.shakeFrequency = r.shakeFrequency;
            out.shakeNote = r.shakeNote;
#else
            (void)problem;
#endif
            return out;
        }

        void storePhysics(const PhysicsCheck &check, PlanRecord &record)
        {
            record.physicsRan = true;
            record.physicsPass = check.pass;
            record.physicsLifted = check.lifted;
            record.physicsDrift = check.drift;
            record.physicsReason = check.reason;
        }

        std::string physicsSummary(const PlanRecord &record)
        {
            if (!record.physicsRan)
                return "";
            std::ostringstream os;
            os << "physics: " << (record.physicsPass ? "pass" : "FAIL") << "  drift " << std::fixed
               << std::setprecision(3) << record.physicsDrift << " m  lifted " << (record.physicsLifted ? "yes" : "no");
            if (!record.physicsReason.empty())
                os << "  (" << record.physicsReason << ")";
            os << "\n";
            return os.str();
        }
    }  // namespace tools
}  // namespace ompl_grasp
