#include "planet/generator/pointer_tree.h"
