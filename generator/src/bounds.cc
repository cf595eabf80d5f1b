#include "planet/generator/bounds.h"
