#pragma once
/// The radar board's virtual array: where each of the 12 virtual antennas (3 TX x 4 RX, TDM-MIMO) sits, in
/// half wavelengths, in the order the radar cube holds them.
///
/// The TX and RX offsets are TI's own, from the mmWave SDK's board file `ti/board/antenna_geometry.c`
/// (`ANTDEF_AntGeometry`: per antenna an azimuth and an elevation offset "expressed in Lambda/2"):
///
/// | board | TX1, TX2, TX3 (az, el) | RX1..RX4 (az, el) |
/// |---|---|---|
/// | AWR1843BOOST / IWR6843ISK (`gAntDef_default`) | (0,1) (2,0) (4,1) | (0,0) (1,0) (2,0) (3,0) |
/// | IWR6843AOP (`gAntDef_IWR6843AOP`) | (0,0) (2,2) (0,2) | (1,1) (1,0) (0,1) (0,0) |
///
/// The AOP's RX2 and RX4 patches are fed the other way round: their signals come inverted, which the .cfg
/// undoes. TI's mmWave Visualizer 3.5 writes `compRangeBiasAndRxChanPhase 0.0 1 0 -1 0 1 0 -1 0 ...` (+1, -1,
/// +1, -1 for each TX) for its xWR68xx_AOP platform; the BOOST's is all +1.
///
/// A virtual antenna is a TX's offset plus an RX's. TI's elevation offset counts the other way from the
/// simulator's row (TX2 is one row off TX1 and TX3 on the BOOST, lambda/2 higher in REFERENCE.md and in the
/// simulator since its first version): rows here are TI's negated, shifted to start at 0. The sign of the row
/// axis changes no point, since the chip's elevation estimate reads the same table. The cube's TX order is the
/// .cfg's chirp order (`chirpCfg` TX masks within `frameCfg`'s chirps).
///
/// The BOOST's azimuth FFT runs over its 8-element row and its elevation comes from the phase of the raised
/// row (REFERENCE.md section 2); the AOP's virtual array is a 4 x 4 grid with four holes, two rows of 4 and two
/// of 2, so its angles come from an azimuth FFT per row and an elevation FFT across the rows at the azimuth
/// peak, which resolves elevation as finely as azimuth (about 29 deg).

#include <array>
#include <string>
#include <string_view>

#include "estimator/radar_config.hpp"

namespace mrio::sim {

/// The boards the simulator models.
enum class ArrayBoard {
  kAwr1843Boost,  ///< AWR1843BOOST (and the IWR6843ISK, same table): 8 in a row, 4 raised by lambda/2
  kIwr6843Aop,    ///< IWR6843AOP, antennas on package: a 4 x 4 grid with four holes
};

/// "awr1843boost" or "iwr6843aop" (the scenario's `radar.array`).
std::string_view board_name(ArrayBoard board);
/// The board of a name board_name gives; throws Error listing the names otherwise.
ArrayBoard board_from_name(std::string_view name);
/// "TI AWR1843BOOST" or "TI IWR6843AOP" (a dataset's radar model).
std::string board_model(ArrayBoard board);

struct VirtualAntenna {
  int tx = 0, rx = 0;  ///< which TX (1..3) and RX (1..4) it is
  int az = 0, el = 0;  ///< column and row [lambda/2], both from 0; the row is up, the column to TI's x (right)
  int polarity = 1;    ///< -1 where the board inverts the signal (the AOP's RX2 and RX4)
};

struct VirtualArray {
  ArrayBoard board = ArrayBoard::kAwr1843Boost;
  std::array<VirtualAntenna, 12> antennas{};  ///< radar-cube order
  int columns = 0, rows = 0;                  ///< extent of the grid [lambda/2 steps]
};

/// The board's virtual array for a .cfg's chirps. Throws Error naming the .cfg unless its frame runs 3 chirps,
/// each with one TX, the three TX once each, and all 4 RX.
VirtualArray virtual_array(ArrayBoard board, const RadarConfig& cfg);

}  // namespace mrio::sim
