#pragma once
// `flatflight campaign SPEC`: a robustness campaign on this machine's cores, or one flight of
// it replayed alone (campaign/campaign_spec.h).

#include <optional>
#include <string>

namespace flatflight::app {

struct CampaignOptions {
  std::string spec;
  std::string out_dir = "out/campaign";
  unsigned threads = 0;                   ///< 0: every core
  std::optional<std::size_t> replay;      ///< fly this flight alone, with its log
  std::optional<std::string> controller;  ///< the replayed flight's controller (default first)
  std::optional<std::size_t> flights;     ///< override the spec's number of flights
  std::optional<std::string> dask;        ///< a Dask scheduler: fly there (flatflight.campaign)
  bool plot = false;                      ///< also the figures (flatflight/plot.py)
  std::optional<std::string> map_keys;    ///< the failure map's two drawn values, "KEY_X,KEY_Y"
};
/// Writes flights.csv and summary.json (or, replaying, fly's run directory); prints the table.
int run_campaign(const CampaignOptions& o);

}  // namespace flatflight::app
