#include "planet/generator/stats.h"
