// SPDX-License-Identifier: MIT
// What a run records into its bundle (recorder.hpp).
#include "recorder.hpp"

#include <cstring>

#include "record_line.hpp"

namespace hil {

namespace {
constexpr uint8_t kFirstPrintable = 0x20, kPastPrintable = 0x7F;  // ASCII space .. tilde
constexpr char kUnprintable = '.';
bool printable(uint8_t b) { return b >= kFirstPrintable && b < kPastPrintable; }

void header(CappedFile &f, const char *text) { f.write(text, std::strlen(text)); }
}  // namespace

Recorder::Recorder(const RunConfig &cfg) {
    if (!cfg.record) return;
    budget_.left = cfg.max_bundle_bytes;
    trace_.open(cfg.bundle_dir + "/trace.csv", cfg.max_file_bytes, budget_);
    events_.open(cfg.bundle_dir + "/events.tsv", cfg.max_file_bytes, budget_);
    // Every USART whose TX pin the board or the case names: its bytes with their times.
    link_usart_ = cfg.board.link.usart ? cfg.board.link.usart : 1;
    std::vector<unsigned> ports = {link_usart_, cfg.board.console.usart};
    for (const SerialPort &p : cfg.inputs.ports) ports.push_back(p.usart);
    for (unsigned n : ports) {
        if (n == 0 || n > kUsarts || ports_[n]) continue;
        ports_[n].open(cfg.bundle_dir + "/uart" + std::to_string(n) + "_tx.tsv", cfg.max_file_bytes, budget_);
        header(ports_[n], "t_ns\tbyte\tchar\n");
    }
    console_.open(cfg.bundle_dir + "/console.txt", cfg.max_file_bytes, budget_);
    std::string columns = "t_s,reference_rad,angle_rad,rate_rad_s,disturbance_N_m,";
    for (unsigned m = 0; m < kRigMotors; ++m) columns += esc_column(m) + ",";
    columns += "fw_reference_rad,fw_angle_rad,fw_rate_rad_s,fw_command,fw_disturbance,fw_mode,fw_status,"
               "fw_faults,fw_loop,fw_work_us,fw_stack_free";
    for (const NamedPin &p : cfg.trace_pins) columns += ",pin_" + p.name;
    columns += "\n";
    header(trace_, columns.c_str());
    header(events_, "t_ns\tkind\tdetail\n");
}

void Recorder::event(Time t, const char *kind, const std::string &text) {
    if (!events_) return;
    RecordLine().i(t).ch('\t').str(kind, std::strlen(kind)).ch('\t').str(text.data(), text.size()).write(events_);
}

void Recorder::trace_row(Time t, double reference_rad, const RigState &s, const hlink::Telemetry &fw, const std::vector<int> &pins) {
    if (!trace_) return;
    RecordLine row;
    row.fixed(to_seconds(t), 6).ch(',').num(reference_rad, 6).ch(',');
    row.num(s.angle_rad, 9).ch(',').num(s.rate_rad_s, 9).ch(',').num(s.disturbance_N_m, 6);
    for (double pulse : s.pulse_s) row.ch(',').fixed(pulse * 1e6, 3);
    for (float v : {fw.reference_rad, fw.angle_rad, fw.rate_rad_s, fw.command, fw.disturbance})
        row.ch(',').num(static_cast<double>(v), 6);
    for (uint64_t v : {uint64_t{fw.mode}, uint64_t{fw.status}, uint64_t{fw.faults}, uint64_t{fw.loop_count},
                       uint64_t{fw.work_us}, uint64_t{fw.stack_free}})
        row.ch(',').u(v);
    for (int level : pins) {  // -1: undriven, an empty cell
        row.ch(',');
        if (level >= 0) row.u(static_cast<uint64_t>(level));
    }
    row.write(trace_);
}

void Recorder::usart_byte(unsigned usart, Time t, uint8_t byte) {
    if (usart == 0 || usart > kUsarts || !ports_[usart]) return;
    CappedFile &f = ports_[usart];
    RecordLine().i(t).ch('\t').hex2(byte).ch('\t').ch(printable(byte) ? static_cast<char>(byte) : kUnprintable).write(f);
}

void Recorder::console_byte(uint8_t byte) {
    if (console_) console_.put(printable(byte) || byte == '\n' ? static_cast<char>(byte) : kUnprintable);
}

std::vector<std::string> Recorder::capped() const {
    std::vector<std::string> names;
    for (const CappedFile *f : {&trace_, &events_, &console_})
        if (f->capped()) names.push_back(f->name());
    for (const CappedFile &f : ports_)
        if (f.capped()) names.push_back(f.name());
    return names;
}

void Recorder::close() {
    for (CappedFile *f : {&trace_, &events_, &console_}) f->close();
    for (CappedFile &f : ports_) f.close();
}

}  // namespace hil
