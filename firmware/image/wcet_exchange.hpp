// The two files the timing image (wcet_image.cpp) and windhover-wcet --target cortex-m7
// (tools/lib/timing) exchange through semihosting, defined once for both sides. All words are
// 32-bit little-endian.
//
// Stream file (host -> image): kStreamMagic, kStreamVersion, then the words at the kStream*
// offsets, the episodes' seeds (one word each) from kStreamHeaderBytes on, the flight
// configuration's command line (kStreamConfigBytes of text; the image applies it, then the
// trajectory, estimator and schedule words, which agree with it), then per tick a head
// word (frame count | kEpisodeStart), the recorded command digest, and its frames
// (kStreamFrameBytes each: id | kExtendedBit, length, 8 data bytes).
//
// Record file (image -> host): a header of kRecordHeaderWords words (kRecordMagic,
// kRecordVersion, ticks, the calibration's counter ticks, the probe's own counter ticks), then
// one TickRecord per tick.
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/stage_probe.hpp"

namespace windhover::image::wcet {

inline constexpr char kStreamMagic[4] = {'W', 'H', 'S', 'T'};
inline constexpr std::uint32_t kStreamVersion = 4;
// Byte offsets of the stream header's words.
inline constexpr std::size_t kStreamTrajectory = 8;
inline constexpr std::size_t kStreamEstimator = 12;
inline constexpr std::size_t kStreamTicks = 16;
inline constexpr std::size_t kStreamFrames = 20;
inline constexpr std::size_t kStreamEpisodes = 24;
inline constexpr std::size_t kStreamBatchUnitsPerTick = 28;
inline constexpr std::size_t kStreamAccumulateRows = 32;
inline constexpr std::size_t kStreamTrialRows = 36;
inline constexpr std::size_t kStreamFactorMacs = 40;
inline constexpr std::size_t kStreamOnlineTrials = 44;
inline constexpr std::size_t kStreamTickBudget = 48;
/// Length in bytes of the flight configuration's command line (the program name, then
/// image_config.hpp's key=value tokens as windhover-pil writes them: trajectory, estimator,
/// vehicle, schedule and, on real sensors, the NavConfig), which follows the episodes' seeds,
/// padded with spaces to a multiple of 4.
inline constexpr std::size_t kStreamConfigBytes = 52;
inline constexpr std::size_t kStreamHeaderBytes = 56;
inline constexpr std::uint32_t kEpisodeStart = 0x10000u;  ///< in a tick's head word
inline constexpr std::uint32_t kFrameCountMask = 0xFFFFu;
inline constexpr std::uint32_t kExtendedBit = 0x80000000u;  ///< in a frame's id word
inline constexpr std::size_t kStreamFrameBytes = 16;

inline constexpr std::uint32_t kRecordMagic = 0x52435357u;  ///< "WSCR"
inline constexpr std::uint32_t kRecordVersion = 2;
inline constexpr std::size_t kRecordHeaderWords = 5;
inline constexpr std::size_t kRecordHeaderBytes = 4 * kRecordHeaderWords;

/// One tick's costs and the estimators' phases around it.
struct TickRecord {
  std::uint32_t total;                        ///< counter ticks of the whole tick
  std::uint32_t stage[hal::kStageCount];      ///< counter ticks per stage
  std::uint8_t entries[hal::kStageCount];     ///< entries per stage (work units)
  std::uint8_t before[3];                     ///< each estimator's phase before the tick
  std::uint8_t after[3];                      ///< and after it
  std::uint8_t trials[3];                     ///< online trials in the tick
  std::uint8_t reset[3];                      ///< 1: the estimator reset in the tick
  std::uint8_t snapshot;                      ///< 1: the tick had a fresh snapshot
  std::uint8_t neuro;                         ///< 1: neuro mode
  std::uint8_t reserved[4 - (hal::kStageCount + 14) % 4];  ///< 0: the digest word aligned
  std::uint32_t digest;                       ///< digest of the commands the tick sent
};
static_assert(sizeof(TickRecord) == 4 + 4 * hal::kStageCount + hal::kStageCount + 12 + 2 +
                                        (4 - (hal::kStageCount + 14) % 4) + 4,
              "no padding: the host reads the fields at their offsets");
inline constexpr std::size_t kRecordBytes = sizeof(TickRecord);

}  // namespace windhover::image::wcet
