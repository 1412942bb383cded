// SPDX-License-Identifier: BSD-3-Clause
// frames.csv and summary.json on a full disk (a file-size limit stands in for it): an error naming
// the file. On 9cb03b6 a frames.csv smaller than std::ofstream's buffer was written only when the
// stream was destroyed, unchecked, and the run exited 0 with the file cut short.
#include <gtest/gtest.h>

#include <functional>

#include <string>
#include <vector>

#include "test_data.hpp"
#include "test_text.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/eval/run_files.hpp"
#include "vkvio/io/file_size_limit.hpp"

namespace vkvio::eval {
namespace {

using test::error_of;

TEST(RunFilesOnAFullDisk, AFrameListCutShortIsAnErrorNamingTheFile) {
  const std::filesystem::path dir = test::make_temp_dir("run_files_full_disk");
  std::vector<FrameRecord> frames(60);
  for (std::size_t i = 0; i < frames.size(); ++i)
    frames[i].t_ns = 1'000'000'000'000 + static_cast<int64_t>(i) * 50'000'000;
  std::string frames_error, summary_error;
  {
    const io::FileSizeLimit limit(1024);
    frames_error = error_of([&] { write_frames_csv(dir / "frames.csv", frames); });
    RunSummary summary;
    summary.extra = {{"padding", std::string(4000, 'x')}};
    summary_error = error_of([&] { write_run_summary(dir / "summary.json", summary); });
  }
  EXPECT_NE(frames_error.find((dir / "frames.csv").string() + ": write failed"), std::string::npos) << frames_error;
  EXPECT_NE(summary_error.find((dir / "summary.json").string() + ": write failed"), std::string::npos) << summary_error;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vkvio::eval
