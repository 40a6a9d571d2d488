// sigma.cpp — rfbi from C++, through the same public API as sigma.c
// (<rfbi/rfbi.h>, whose declarations are extern "C"): the standard
// deviation of the first output (y1) of one configuration, given as
// KEY=VALUE arguments, printed as its line of `rfbi sigma --format csv`.
// Built against the installed library (docs/library.md):
//
//     g++ sigma.cpp $(pkg-config --cflags --libs rfbi) -o sigma-cpp
//     ./sigma-cpp Ts=0.8 mu=0.04
#include <rfbi/rfbi.h>

#include <cstdio>
#include <string>
#include <vector>

int main(int argc, char **argv)
{
    rfbi_config *c = nullptr;
    if (rfbi_config_alloc(&c) != RFBI_OK)
        return 1;
    for (int i = 1; i < argc; i++) {
        const std::string kv = argv[i];
        const std::string::size_type eq = kv.find('=');
        if (eq == std::string::npos ||
            rfbi_config_set(c, kv.substr(0, eq).c_str(), kv.substr(eq + 1).c_str()) != RFBI_OK) {
            std::fprintf(stderr, "sigma-cpp: %s\n",
                         eq == std::string::npos ? "not KEY=VALUE" : rfbi_config_error(c));
            rfbi_config_free(c);
            return 2;
        }
    }
    size_t nq = 0;
    int st = rfbi_output_count(c, &nq);
    std::vector<double> sigma(nq);
    char name[32] = "";
    if (st == RFBI_OK)
        st = rfbi_sigma(c, sigma.data(), sigma.size());
    if (st == RFBI_OK)
        st = rfbi_output_name(c, 0, name, sizeof name, nullptr);
    if (st != RFBI_OK) {
        std::fprintf(stderr, "sigma-cpp: %s (%s)\n", rfbi_config_error(c), rfbi_strerror(st));
        rfbi_config_free(c);
        return 1;
    }
    std::printf("%s,%.10e\n", name, sigma[0]);
    rfbi_config_free(c);
    return 0;
}
