// The built-in estimation methods: one line per method (issue 14). A new method adds its folder
// engine/methods/NAME/ (CMake finds its sources) and one line here.

#include "glassbench/engine/registry.h"
#include "methods/depth_icp/depth_icp.h"
#include "methods/linemod/linemod.h"
#include "methods/lysenkov2012/lysenkov2012.h"
#include "methods/ppf/ppf.h"
#include "methods/sift_motion/sift_motion.h"
#include "methods/teng_surface/teng_surface.h"
#include "methods/unmeasurable_area/unmeasurable_area.h"
#include "methods/xu2020/xu2020.h"

namespace glassbench::engine {

void RegisterBuiltinMethods(Registry* registry) {
  registry->Register(Lysenkov2012Method());
  registry->Register(DepthIcpMethod());
  registry->Register(PpfMethod());
  registry->Register(LinemodMethod());
  registry->Register(TengSurfaceMethod());
  registry->Register(SiftMotionMethod());
  registry->Register(UnmeasurableAreaMethod());
  registry->Register(Xu2020Method());
}

}  // namespace glassbench::engine
