#include "crane.h"
