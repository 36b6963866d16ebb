<?xml version="1.0" encoding="UTF-8"?>
<!-- Edge types: one 3.0 m lane per direction; the ring has priority over the stubs at the
     T-intersections. Speeds [m/s]: <= 5 m/s in lanes (the minivan's). -->
<types xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/types_file.xsd">
    <type id="ring" numLanes="1" speed="5.00" width="3.00" priority="2" spreadType="right"/>
    <type id="stub" numLanes="1" speed="5.00" width="3.00" priority="1" spreadType="right"/>
</types>
