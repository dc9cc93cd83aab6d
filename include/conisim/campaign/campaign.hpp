#pragma once
// The campaign component in one include: the campaign file and its expansion (spec), the
// records and their journal, campaign.h5 (campaign_file), running (runner, on worker_pool),
// merging shards (merge) and replaying a trial (replay). The table and the regression floors
// have their own headers (table.hpp, regression.hpp).
#include "conisim/campaign/campaign_file.hpp"
#include "conisim/campaign/journal.hpp"
#include "conisim/campaign/merge.hpp"
#include "conisim/campaign/records.hpp"
#include "conisim/campaign/replay.hpp"
#include "conisim/campaign/runner.hpp"
#include "conisim/campaign/spec.hpp"
