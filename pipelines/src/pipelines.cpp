#include "omnisim/pipelines/pipelines.h"

#include "omnisim/pipelines/gamallo.h"
#include "omnisim/pipelines/msl_match.h"
#include "omnisim/pipelines/stuttgart.h"
#include "omnisim/pipelines/sun2004.h"
#include "omnisim/pipelines/vstereo.h"

namespace omnisim::pipelines {

void AddPipelines(runner::Registry* registry) {
  AddSun2004(registry);
  AddGamallo(registry);
  AddStuttgart(registry);
  AddVStereo(registry);
  AddMslMatch(registry);
}

}  // namespace omnisim::pipelines
