/* ompl_grasp: what the scene reader (Scene.cpp) and writer (SceneWriter.cpp) share. */
#ifndef OMPL_GRASP_VALIDITY_SCENE_INTERNAL_H
#define OMPL_GRASP_VALIDITY_SCENE_INTERNAL_H

namespace ompl_grasp
{
    namespace scene_detail
    {
        /** The one frame scene poses may be given in (MoveIt's planning frame of the bundled scenes). */
        constexpr const char *kWorldFrame = "base_link";
    }  // namespace scene_detail
}  // namespace ompl_grasp

#endif
