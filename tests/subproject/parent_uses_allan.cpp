// The parent project's program: allan's headers, its generated version header included, reach it through
// allan::allan. Prints allan::version().

#include <allan/version.hpp>

#include <cstdio>

int main() {
    std::printf("%s\n", allan::version());
    return 0;
}
