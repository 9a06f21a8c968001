#include "sim/antenna_array.hpp"

#include <algorithm>
#include <bit>

#include "estimator/error.hpp"

namespace mrio::sim {

namespace {

struct Offset {
  int az, el;  // TI's ANTDEF_AntOffset: azimuthOffset, elevationOffset [lambda/2]
};
struct BoardTable {
  Offset tx[3];
  Offset rx[4];
  int rx_polarity[4];
};

// mmWave SDK ti/board/antenna_geometry.c, gAntDef_default (xWR1843 / xWR6843 EVMs) and gAntDef_IWR6843AOP.
// The polarities: the RX phase compensation TI's Visualizer writes for each board.
constexpr BoardTable kBoost{{{0, 1}, {2, 0}, {4, 1}}, {{0, 0}, {1, 0}, {2, 0}, {3, 0}}, {1, 1, 1, 1}};
constexpr BoardTable kAop{{{0, 0}, {2, 2}, {0, 2}}, {{1, 1}, {1, 0}, {0, 1}, {0, 0}}, {1, -1, 1, -1}};

}  // namespace

std::string_view board_name(ArrayBoard board) {
  return board == ArrayBoard::kIwr6843Aop ? "iwr6843aop" : "awr1843boost";
}

ArrayBoard board_from_name(std::string_view name) {
  if (name == "awr1843boost") return ArrayBoard::kAwr1843Boost;
  if (name == "iwr6843aop") return ArrayBoard::kIwr6843Aop;
  throw Error("'" + std::string(name) + "' is not one of awr1843boost, iwr6843aop");
}

std::string board_model(ArrayBoard board) {
  return board == ArrayBoard::kIwr6843Aop ? "TI IWR6843AOP" : "TI AWR1843BOOST";
}

VirtualArray virtual_array(ArrayBoard board, const RadarConfig& cfg) {
  const BoardTable& table = board == ArrayBoard::kIwr6843Aop ? kAop : kBoost;
  const std::string where = cfg.name + ": the " + board_model(board) + " array needs ";
  if (cfg.rx_mask != 0b1111) throw Error(where + "all 4 RX (channelCfg rx mask 15)");
  const int chirps = cfg.frame.chirp_end - cfg.frame.chirp_start + 1;
  if (chirps != 3) throw Error(where + "3 chirps a loop, one per TX (frameCfg runs " + std::to_string(chirps) + ")");
  VirtualArray out;
  out.board = board;
  int seen = 0;
  for (int i = 0; i < 3; ++i) {
    const int chirp = cfg.frame.chirp_start + i;
    const auto it = std::find_if(cfg.chirps.begin(), cfg.chirps.end(),
                                 [chirp](const ChirpCfg& c) { return chirp >= c.start && chirp <= c.end; });
    if (it == cfg.chirps.end()) throw Error(where + "a chirpCfg for chirp " + std::to_string(chirp));
    if (std::popcount(it->tx_mask) != 1 || it->tx_mask > 0b100)
      throw Error(where + "one TX per chirp (chirp " + std::to_string(chirp) + " has TX mask " +
                  std::to_string(it->tx_mask) + ")");
    const int tx = std::countr_zero(it->tx_mask);
    if (seen & (1 << tx)) throw Error(where + "each TX once (TX" + std::to_string(tx + 1) + " twice)");
    seen |= 1 << tx;
    for (int rx = 0; rx < 4; ++rx) {
      VirtualAntenna& a = out.antennas[static_cast<std::size_t>(4 * i + rx)];
      a.tx = tx + 1;
      a.rx = rx + 1;
      a.az = table.tx[tx].az + table.rx[rx].az;
      a.el = -(table.tx[tx].el + table.rx[rx].el);  // TI's elevation offset counts down from our row
      a.polarity = table.rx_polarity[rx];
    }
  }
  int min_el = 0, max_az = 0, max_el = -1000;
  for (const auto& a : out.antennas) min_el = std::min(min_el, a.el);
  for (auto& a : out.antennas) {
    a.el -= min_el;
    max_az = std::max(max_az, a.az);
    max_el = std::max(max_el, a.el);
  }
  out.columns = max_az + 1;
  out.rows = max_el + 1;
  return out;
}

}  // namespace mrio::sim
