/* ompl_grasp: CertifiedMotionValidator's proof allocates nothing after warm-up (global operator new is counted). */
#include <atomic>
#include <cstdlib>
#include <new>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/state_spaces/ArmStateSpace.h"
#include "ompl_grasp/validity/ArmValidityChecker.h"
#include "ompl_grasp/validity/CertifiedMotionValidator.h"
#include "ompl_grasp/validity/Scene.h"
#include "../test_common.h"

namespace
{
    std::atomic<long> allocations{0};
}  // namespace

// Counting replacements of the global allocation functions (this test binary only). GCC, inlining them into the
// standard containers, takes the malloc/free pairs behind new/delete for a mismatch: they are matched here.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void *operator new(std::size_t size)
{
    allocations.fetch_add(1, std::memory_order_relaxed);
    if (void *p = std::malloc(size == 0 ? 1 : size))
        return p;
    throw std::bad_alloc();
}

void *operator new[](std::size_t size)
{
    return operator new(size);
}

void operator delete(void *p) noexcept
{
    std::free(p);
}

void operator delete[](void *p) noexcept
{
    std::free(p);
}

void operator delete(void *p, std::size_t) noexcept
{
    std::free(p);
}

void operator delete[](void *p, std::size_t) noexcept
{
    std::free(p);
}

using namespace ompl_grasp;

namespace
{
    void expectNoAllocationAfterWarmUp(const std::string &sceneFile, const std::vector<SceneObject> &extra = {})
{
    Scene scene = loadScene(ompl_grasp_test::sourcePath(sceneFile));
    scene.objects.insert(scene.objects.end(), extra.begin(), extra.end());
    RobotModelOptions opt;
    opt.X_WB = scene.basePose->toIsometry();
    auto model = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf(), opt);
    auto collision = std::make_shared<CollisionScene>(model, scene.objects);
    auto space = std::make_shared<ArmStateSpace>(model);
    auto si = std::make_shared<ompl::base::SpaceInformation>(space);
    auto checker = std::make_shared<ArmValidityChecker>(si, collision);
    si->setStateValidityChecker(checker);
    si->setup();
    Eigen::VectorXd closed = model->openHand();
    closed[model->handJointIndex("bh_j12")] = 1.0;
    model->applyMimic(closed);
    checker->setHandVariants({closed});
    CertifiedMotionValidator cmv(si, *checker);
    cmv.attachObject("grasp_frame", ShapeSpec{ShapeType::Sphere, {0.03}},
                     Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, 0.05)));

    // segments of every kind: free, colliding, long, short, from random valid states
    ompl::RNG rng(13);
    std::vector<std::pair<ArmVector, ArmVector>> segments;
    while (segments.size() < 300)
    {
        ArmVector a, d;
        for (int i = 0; i < kArmDof; ++i)
        {
            a[i] = rng.uniformReal(model->armLower()[i], model->armUpper()[i]);
            d[i] = rng.gaussian01();
        }
        const ArmVector b = a + rng.uniformReal(0.01, 1.0) * d.normalized();
        if (model->withinArmLimits(b) && checker->isValid(a))
            segments.emplace_back(a, b);
    }
    ompl::base::ScopedState<> s1(space), s2(space), last(space);
    auto pass = [&] {
        int certified = 0;
        for (const auto &s : segments)
        {
            certified += cmv.certify(s.first, s.second).certified();
            certified += cmv.certifyMovingHand(s.first, s.second, model->openHand(), closed).certified();
            ArmStateSpace::copyFromArm(s.first, s1.get());
            ArmStateSpace::copyFromArm(s.second, s2.get());
            std::pair<ompl::base::State *, double> lastValid(last.get(), 0.0);
            certified += cmv.checkMotion(s1.get(), s2.get(), lastValid);
        }
        return certified;
    };
    const int warm = pass();
    const long before = allocations.load();
    const int again = pass();
    const long after = allocations.load();
    EXPECT_EQ(warm, again);
    EXPECT_GT(again, 0);
    EXPECT_EQ(after - before, 0) << "allocations in the certification hot path after warm-up";
}
}  // namespace

TEST(CertifiedMotionValidatorAlloc, NoAllocationAfterWarmUp)
{
    expectNoAllocationAfterWarmUp("scenes/motion_bench_maker/table.yaml");
}

TEST(CertifiedMotionValidatorAlloc, NoAllocationAfterWarmUpWithAPlane)
{
    // a floor plane (a box slab for FCL) 5 cm under the table legs' feet. Mesh obstacles are not covered: FCL 0.7's
    // shape-mesh collide() and distance() allocate 2 blocks per call (measured), inside FCL
    SceneObject floor;
    floor.id = "Floor";
    ScenePlane plane;
    plane.coef = Eigen::Vector4d(0, 0, 1, 0.05);
    floor.planes.push_back(plane);
    expectNoAllocationAfterWarmUp("scenes/motion_bench_maker/table.yaml", {floor});
}
