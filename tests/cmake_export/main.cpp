#include <iostream>

#include <ompl_grasp/ompl_grasp.h>

int main(int argc, char **argv)
{
    if (argc < 2)
    {
        std::cerr << "usage: consumer ROBOT.urdf\n";
        return 2;
    }
    auto model = ompl_grasp::RobotModel::fromUrdfFile(argv[1]);
    auto space = std::make_shared<ompl_grasp::ArmStateSpace>(model);
    std::cout << "consumer: " << model->name() << " with " << space->getDimension() << " planning joints\n";
    return space->getDimension() == 7 ? 0 : 1;
}
