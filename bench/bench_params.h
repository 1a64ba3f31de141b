// What the noise-library benchmarks share, so that their figures in docs/performance.md describe
// the same noise and the same machine:
// - the noise parameters: the library defaults (K = 1, a = 0.05, so r = 19.5; F0 = 0.0625,
//   w0 = pi / 4), band-limited over F0 in [0.03, 0.09] and w0 in [0, pi];
// - every Highway target this CPU runs and the library has code for, each benchmarked in the
//   same run (the SIMD benchmarks are registered once per target, the target's name last in
//   their names), with the CPU's name in the context;
// - a reporter that prints, after the usual output, the ratios between benchmarks of this run
//   (from the medians of the repetitions), one column per target.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <hwy/targets.h>

#include "gabor/params.h"
#include "noise_simd.h"

namespace gabor::bench {

inline GaborParams benchParams(NoiseType type, int impulses = 64) {
    GaborParams p;
    p.type = type;
    p.impulsesPerKernel = impulses;
    if (type == NoiseType::BandLimited) {
        p.F0Min = 0.03;
        p.F0Max = 0.09;
        p.w0Min = 0.0;
        p.w0Max = 3.141592653589793;
    }
    return p;
}

// A Highway target to benchmark: its bit (hwy::HWY_AVX2 ...) and name.
struct SimdTarget {
    std::int64_t bit = 0;
    std::string name;
};

// The targets of this CPU that the noise library was compiled for, best first.
inline std::vector<SimdTarget> simdTargets() {
    std::vector<SimdTarget> out;
    for (std::int64_t bit : detail::supportedSimdTargets())
        out.push_back({bit, hwy::TargetName(bit)});
    return out;
}

// Makes the library's dynamic dispatch choose `target` from now on (the next call re-chooses).
inline void useTarget(const SimdTarget& target) {
    hwy::SetSupportedTargetsForTest(target.bit);
}

// The CPU's name as the OS reports it (Linux: /proc/cpuinfo), else "unknown".
inline std::string cpuName() {
    std::ifstream in("/proc/cpuinfo");
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("model name", 0) == 0) {
            const auto colon = line.find(':');
            if (colon != std::string::npos && colon + 2 <= line.size())
                return line.substr(colon + 2);
        }
    }
    return "unknown";
}

// Console (or --benchmark_format) output as usual, then a table of the ratios registered with
// addRatio: rows by label, columns by target, each rate(numerator) / rate(denominator) of
// items_per_second, from the "median" aggregate of the repetitions (else the median of the
// single runs). Printed to stdout after console output, to stderr after other formats.
class RatioReporter : public benchmark::BenchmarkReporter {
public:
    // Call after benchmark::Initialize (the display reporter follows its flags).
    RatioReporter() : display_(benchmark::CreateDefaultDisplayReporter()) {}

    void addRatio(const std::string& row, const std::string& column, const std::string& numerator,
                  const std::string& denominator) {
        if (std::find(rows_.begin(), rows_.end(), row) == rows_.end()) rows_.push_back(row);
        if (std::find(columns_.begin(), columns_.end(), column) == columns_.end()) {
            columns_.push_back(column);
        }
        ratios_[{row, column}] = {numerator, denominator};
    }

    bool ReportContext(const Context& context) override {
        display_->SetOutputStream(&GetOutputStream());
        display_->SetErrorStream(&GetErrorStream());
        return display_->ReportContext(context);
    }

    void ReportRuns(const std::vector<Run>& runs) override {
        display_->ReportRuns(runs);
        for (const Run& run : runs) {
            const auto rate = run.counters.find("items_per_second");
            if (run.error_occurred || rate == run.counters.end()) continue;
            const std::string name = run.run_name.str();
            if (run.run_type == Run::RT_Aggregate) {
                if (run.aggregate_name == "median") medians_[name] = rate->second.value;
            } else {
                single_[name].push_back(rate->second.value);
            }
        }
    }

    void Finalize() override {
        display_->Finalize();
        const bool console = dynamic_cast<benchmark::ConsoleReporter*>(display_) != nullptr;
        std::ostream& out = console ? GetOutputStream() : GetErrorStream();
        std::vector<std::string> lines;
        std::size_t width = 0;
        for (const std::string& row : rows_)
            width = std::max(width, row.size());
        char cell[64];
        std::string header = "Ratios of this run (medians), CPU " + cpuName() + "\n";
        header += std::string(width, ' ');
        for (const std::string& column : columns_) {
            std::snprintf(cell, sizeof cell, " %9s", column.c_str());
            header += cell;
        }
        bool any = false;
        for (const std::string& row : rows_) {
            std::string line = row + std::string(width - row.size(), ' ');
            bool rowHasValue = false;  // rows the benchmark filter left out are not printed
            for (const std::string& column : columns_) {
                const auto entry = ratios_.find({row, column});
                double num = 0.0, den = 0.0;
                if (entry != ratios_.end() && rate(entry->second.first, num) &&
                    rate(entry->second.second, den) && den > 0.0) {
                    std::snprintf(cell, sizeof cell, " %8.2fx", num / den);
                    rowHasValue = true;
                } else {
                    std::snprintf(cell, sizeof cell, " %9s", "-");
                }
                line += cell;
            }
            if (rowHasValue) lines.push_back(line);
            any = any || rowHasValue;
        }
        if (!any) return;
        out << "\n" << header << "\n";
        for (const std::string& line : lines)
            out << line << "\n";
        out.flush();
    }

private:
    bool rate(const std::string& name, double& value) const {
        if (const auto m = medians_.find(name); m != medians_.end()) {
            value = m->second;
            return true;
        }
        const auto s = single_.find(name);
        if (s == single_.end() || s->second.empty()) return false;
        std::vector<double> v = s->second;
        std::sort(v.begin(), v.end());
        const std::size_t n = v.size();
        value = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
        return true;
    }

    benchmark::BenchmarkReporter* display_;
    std::vector<std::string> rows_, columns_;
    std::map<std::pair<std::string, std::string>, std::pair<std::string, std::string>> ratios_;
    std::map<std::string, double> medians_;
    std::map<std::string, std::vector<double>> single_;
};

// The context lines every noise benchmark prints: the CPU and the targets it benchmarks.
inline void addMachineContext(const std::vector<SimdTarget>& targets) {
    std::string names;
    for (const SimdTarget& t : targets)
        names += (names.empty() ? "" : " ") + t.name;
    benchmark::AddCustomContext("cpu", cpuName());
    benchmark::AddCustomContext("highway_targets", names);
}

}  // namespace gabor::bench
