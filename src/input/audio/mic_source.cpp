#include "input/audio/mic_source.hpp"
