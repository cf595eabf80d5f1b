#include "planet/proto/formats.h"
