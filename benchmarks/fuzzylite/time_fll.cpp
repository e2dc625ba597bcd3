// Times fuzzylite's engine->process() on a .fll file, one evaluation per input row.
//
//   time_fll FILE.fll ROWS_FILE ROUNDS
//
// ROWS_FILE holds whitespace-separated input values, one row per line (as many values as the
// engine has inputs). Each round evaluates every row once; the program prints one line per
// round with the mean nanoseconds per evaluation, then a line "checksum VALUE" (the sum of the
// first output over the last round, so the work cannot be optimised away and the outputs can
// be compared with adaptfuzz's).
#include <fl/Headers.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: %s FILE.fll ROWS_FILE ROUNDS\n", argv[0]);
        return 2;
    }
    fl::Engine* engine = fl::FllImporter().fromFile(argv[1]);
    std::string status;
    if (!engine->isReady(&status)) {
        std::fprintf(stderr, "engine not ready: %s\n", status.c_str());
        return 1;
    }
    const std::size_t ni = engine->numberOfInputVariables();
    std::vector<double> rows;
    std::ifstream in(argv[2]);
    double v;
    while (in >> v) rows.push_back(v);
    if (ni == 0 || rows.size() % ni != 0) {
        std::fprintf(stderr, "%s: expected rows of %zu values\n", argv[2], ni);
        return 1;
    }
    const std::size_t n = rows.size() / ni;
    const int rounds = std::atoi(argv[3]);
    std::vector<fl::InputVariable*> inputs(engine->inputVariables());
    fl::OutputVariable* out = engine->getOutputVariable(0);
    double checksum = 0.0;
    for (int r = 0; r < rounds; ++r) {
        checksum = 0.0;
        auto t0 = std::chrono::steady_clock::now();
        for (std::size_t k = 0; k < n; ++k) {
            for (std::size_t i = 0; i < ni; ++i) inputs[i]->setValue(rows[k * ni + i]);
            engine->process();
            double y = out->getValue();
            if (!std::isnan(y)) checksum += y;
        }
        auto t1 = std::chrono::steady_clock::now();
        std::printf("%.3f\n", std::chrono::duration<double, std::nano>(t1 - t0).count() / n);
    }
    std::printf("checksum %.17g\n", checksum);
    delete engine;
    return 0;
}
