<?xml version="1.0" encoding="UTF-8"?>
<!-- The block_mix demand without its courteous cars: the ordinary ones alone, for their
     time loss without the courteous cars (ordinary.sumocfg), and a scenario the plugin must
     leave as it is (tests/test_plugin.py). The vType "courteous" is defined, no car has it. -->
<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <vType id="courteous" length="5.1" width="2.0" minGap="1.5" maxSpeed="5.0" color="0,0.6,1"/>
    <vType id="car" length="4.5" width="1.8" minGap="2.0" maxSpeed="8.0" accel="2.0" decel="4.5" sigma="0" speedDev="0"/>

    <trip id="car_0" type="car" depart="1.00" from="entry_NW_W" to="exit_NE_E" departLane="best" departSpeed="max"/>
    <trip id="car_park" type="car" depart="4.00" from="entry_ST_S" to="exit_NT_N" departLane="best">
        <stop parkingArea="P_E_out_2" duration="20"/>
    </trip>
    <trip id="car_1" type="car" depart="6.00" from="entry_SE_S" to="exit_NW_N" departLane="best" departSpeed="max"/>
    <trip id="car_2" type="car" depart="10.00" from="entry_NE_N" to="exit_SW_S" departLane="best" departSpeed="max"/>
    <trip id="car_3" type="car" depart="15.00" from="entry_SW_W" to="exit_NE_E" departLane="best" departSpeed="max"/>
    <trip id="car_4" type="car" depart="20.00" from="entry_NW_W" to="exit_SE_E" departLane="best" departSpeed="max"/>
</routes>
