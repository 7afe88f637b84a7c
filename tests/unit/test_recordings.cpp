// SPDX-License-Identifier: MIT
// Reading a bundle's recordings back for the verdict (evaluate.cpp): trace.csv by column,
// events.tsv in time order, uart1_tx.tsv; a torn last line (the emulator killed
// mid-write) ends the trace, and no line is lost at the reader's buffer boundaries.
#include <gtest/gtest.h>

#include <filesystem>

#include "evaluate.hpp"
#include "temp_file.hpp"

using namespace hil;
namespace fs = std::filesystem;

TEST(Recordings, TraceColumnsByNameAndATornLastRowIsDropped) {
    const std::string path = write_temp("rec_trace.csv", "t_s,angle_rad,esc1_us\n0.001,0.5,1000.25\n0.002,-1e-05,1100\n0.003,0.7");
    const Trace t = read_trace(path);
    ASSERT_EQ(t.rows, 2u);
    EXPECT_DOUBLE_EQ(t.col.at("t_s")[1], 0.002);
    EXPECT_DOUBLE_EQ(t.col.at("angle_rad")[1], -1e-05);
    EXPECT_DOUBLE_EQ(t.col.at("esc1_us")[0], 1000.25);
    EXPECT_EQ(t.col.at("esc1_us").size(), 2u);
}

TEST(Recordings, MissingTraceIsAnInputError) {
    EXPECT_THROW(read_trace((fs::temp_directory_path() / "hil_unit_rec_no_such_trace.csv").string()), InputError);
}

TEST(Recordings, ManyRowsAcrossReadBuffersAllArrive) {
    std::string text = "t_s,v\n";
    const int rows = 60000;  // about 1 MB: several of the reader's 256 KiB pieces
    for (int i = 0; i < rows; ++i) text += std::to_string(i) + ".5," + std::to_string(i % 97) + "\n";
    const Trace t = read_trace(write_temp("rec_long.csv", text));
    ASSERT_EQ(t.rows, static_cast<size_t>(rows));
    for (int i = 0; i < rows; i += 997) {
        EXPECT_DOUBLE_EQ(t.col.at("t_s")[i], i + 0.5) << "row " << i;
        EXPECT_DOUBLE_EQ(t.col.at("v")[i], i % 97) << "row " << i;
    }
}

TEST(Recordings, EventsSortedByTimeFilteredByKindWithLongDetails) {
    const std::string long_detail(300000, 'x');  // longer than one read buffer
    const std::string path = write_temp("rec_events.tsv", "t_ns\tkind\tdetail\n200\tccr_write\tCCR1 1100\n100\tgyro_read\tsub 0xA8\n"
                                                      "150\tguest_error\t" + long_detail + "\n300\tpwm_load\tx");
    const auto all = read_events(path);
    ASSERT_EQ(all.size(), 4u);
    EXPECT_EQ(all[0].t_ns, 100);
    EXPECT_EQ(all[1].kind, "guest_error");
    EXPECT_EQ(all[1].detail, long_detail);
    EXPECT_EQ(all[3].detail, "x");  // the last line has no newline
    const auto timing = read_events(path, timing_event_kinds());
    ASSERT_EQ(timing.size(), 3u);
    EXPECT_EQ(timing[0].kind, "gyro_read");
    EXPECT_EQ(timing[1].kind, "ccr_write");
    EXPECT_EQ(timing[2].kind, "pwm_load");
}

TEST(Recordings, UartBytesWithTheirEndTimes) {
    const auto bytes = read_uart(write_temp("rec_uart.tsv", "t_ns\tbyte\tchar\n30760837\tA5\t.\n30804170\t0A\t\\n\n"));
    ASSERT_EQ(bytes.size(), 2u);
    EXPECT_EQ(bytes[0].end_ns, 30760837);
    EXPECT_EQ(bytes[0].value, 0xA5);
    EXPECT_EQ(bytes[1].value, 0x0A);
    EXPECT_EQ(console_text(bytes, 0, 1), ".\n");
}
