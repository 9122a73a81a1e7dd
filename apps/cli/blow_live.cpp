#include "commands.hpp"
namespace flowsculpt::cli {
int run_blow_live(const BlowArgs&) { return 2; }
}
