#pragma once
enum EndpointType { EndpointType_UDP = 1, EndpointType_TCP = 2 };
