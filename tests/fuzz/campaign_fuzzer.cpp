// libFuzzer target for campaign specs: the input is a spec's text, parsed with its base folder
// a directory that does not exist (so that relative base files are refused, not read). Every
// input must end in a campaign or a flatflight::Error; a campaign's resolved text (what a
// cluster's workers receive) must parse back to the same campaign, and its first flight's draw
// must give every parameter its values. Anything else is a bug.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "flatflight/campaign/campaign_spec.h"
#include "flatflight/core/errors.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace flatflight::campaign;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string dir = "/nonexistent-flatflight-fuzz";
  try {
    const CampaignSpec spec = parse_campaign(text, dir, "fuzz");
    const std::string resolved = resolved_yaml(spec);
    if (resolved_yaml(parse_campaign(resolved, dir, "fuzz")) != resolved) std::abort();
    std::size_t values = 0;
    for (const Parameter& p : spec.parameters) values += p.dist.axes;
    const Draw d = draw(spec, 0, 0);
    if (d.values.size() != values || d.overrides.size() < spec.parameters.size()) std::abort();
  } catch (const flatflight::Error&) {
    // A clear error for bad input: expected.
  }
  return 0;
}
