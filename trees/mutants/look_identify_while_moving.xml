<?xml version="1.0" encoding="UTF-8"?>
<!--
  MUTANT (trees/mutants/MUTANTS.toml): SayHello and IdentifyUser inside the face branch of SearchForFace (the paper's left branch, extended): the robot keeps driving while it greets and identifies the person.
-->
<root BTCPP_format="4" main_tree_to_execute="LookForUser">
  <include path="../subtrees/shapes_common.xml"/>

  <BehaviorTree ID="LookForUser">
    <!--
      "To start the BT, the variables name and text are inputted to the Blackboard,
      indicating who the robot should look for, and what to show on the touch-screen."
      ListPois = "PointA;PointB;PointC" is written there too (see the spec).
    -->
    <Sequence name="ReminderRound">
      <!-- "there is an UndockAction Control Action node, that triggers the needed ROS Action to leave the dock station." -->
      <UndockAction name="Undock"/>
      <!--
        "Note that if no face has been detected after checking all the points of
        interest, the tree has a Fallback node, making the robot go back to the dock
        station."
      -->
      <Fallback name="MeetUserOrGoHome">
        <Sequence name="MeetUser">
          <!--
            "similar to the idle behaviour, there is a Parallel structure. - The left
            branch tries to detect a face [...] - The right branch will continue running
            until it returns FAILURE."
            success_count 1: a face ends the search and halts the navigation ("If a face
            is detected while the robot is moving, the robot will stop."); failure_count
            1: the end of the tour ends it (the left branch never fails).
          -->
          <Parallel name="SearchForFace" success_count="1" failure_count="1">
            <Sequence name="GreetFace">
              <SubTree ID="WatchForFace"/>
              <!-- "if any is detected, the robot will say "Hello"" (after stopping: see the header). -->
              <TTSAction name="SayHello" text="Hello"/>
              <!--
                "the robot checks if the username returned by the recogniser matches with the
                name it should look for (BlackBoardCheckString). If this is the case, it will
                display the reminder needed seen in Figure 1. If not, it will ask the user to
                authenticate using credentials."
              -->
              <Fallback name="IdentifyUser">
                <Sequence name="DeliverIfRightUser">
                  <SubTree ID="RecogniseFace" name="RecogniseUser" username="{username}"/>
                  <Fallback name="ReminderOrLogin">
                    <Sequence name="DeliverReminder">
                      <!--
                        BlackBoardCheckString is BT.CPP v3 (removed in v4); a ScriptCondition
                        compares the two string entries exactly as it did.
                      -->
                      <ScriptCondition name="IsTargetUser" code="username == name"/>
                      <!-- "Deliver the reminder using speech and touch screen" -->
                      <GoToWebAction name="ShowReminder" url="http://localhost/shapes/reminder"/>
                      <TTSAction name="SayReminder" text="{text}"/>
                    </Sequence>
                    <GoToWebAction name="AskToAuthenticate" url="http://localhost/shapes/login"/>
                  </Fallback>
                </Sequence>
                <!-- nobody recognised within 5 s: the login page -->
                <GoToWebAction name="ShowLoginPage" url="http://localhost/shapes/login"/>
              </Fallback>
            </Sequence>
            <!--
              "it sends the robot to a list Points of Interests (POI) [...] PointA, PointB
              and PointC (stored in the BT blackboard as ListPois variable). The
              SelectPoiAction pops the first POI, e.g. PointA to the POIgoal variable, and
              uses the GoToPOIAction to send the robot to the target poi. [...] Once the
              robot goes through all points, the right branch will return FAILURE."
              SelectPoiAction fails when ListPois is empty, which fails VisitPois.
            -->
            <Repeat name="VisitPois" num_cycles="-1">
              <Sequence name="VisitNextPoi">
                <SelectPoiAction name="SelectPoi" pois="{ListPois}" goal="{POIgoal}"/>
                <GoToPOIAction name="GoToPoi" poi="{POIgoal}"/>
                <!--
                  "Every time the robot reaches the goal, it says "I am looking for name, I
                  have a reminder"."
                  BT.CPP does not interpolate a port value ("{name}" reads the blackboard
                  only as the whole value), so the sentence is said in three parts. (A
                  Script `'I am looking for ' .. name` would do it in one, but btverify
                  does not verify string concatenation yet.)
                -->
                <Sequence name="SayLookingFor">
                  <TTSAction name="SayIAmLookingFor" text="I am looking for"/>
                  <TTSAction name="SayTheName" text="{name}"/>
                  <TTSAction name="SayIHaveAReminder" text="I have a reminder"/>
                </Sequence>
              </Sequence>
            </Repeat>
          </Parallel>
          <!--
            "Ending the interaction is similar as well, with the difference that when no
            interaction is detected, the robot is sent to its docking station using the
            DockAction, after alerting using speech."
          -->
          <SubTree ID="WaitForInteractionEnd"/>
          <TTSAction name="SayGoodbye" text="Goodbye, I am going back to my dock"/>
          <DockAction name="DockAfterInteraction"/>
        </Sequence>
        <DockAction name="DockWithoutUser"/>
      </Fallback>
    </Sequence>
  </BehaviorTree>

  <TreeNodesModel>
    <Action ID="UndockAction"/>
    <Action ID="DockAction"/>
    <Action ID="SelectPoiAction">
      <inout_port name="pois" type="std::string">points of interest left to visit, separated by ';' (the first is popped)</inout_port>
      <output_port name="goal" type="std::string">the popped point of interest</output_port>
    </Action>
    <Action ID="GoToPOIAction">
      <input_port name="poi" type="std::string">point of interest of the robot's map to navigate to</input_port>
    </Action>
    <Action ID="TTSAction">
      <input_port name="text" type="std::string">text to say (ROS action /tts); &lt;mark name='doTrick trickName=...' /&gt; tags select a motion</input_port>
    </Action>
    <Action ID="GoToWebAction">
      <input_port name="url" type="std::string">web page to show on the touch screen (published on /web/goto)</input_port>
    </Action>
    <Condition ID="ShapesFaceConditional"/>
    <Condition ID="ShapesFaceIdentifConditional">
      <output_port name="username" type="std::string">name of the recognised person (topic /facerecognised)</output_port>
    </Condition>
    <Condition ID="InteractionStatusConditional"/>
    <SubTree ID="WatchForFace"/>
    <SubTree ID="RecogniseFace">
      <output_port name="username" type="std::string">name of the recognised person</output_port>
    </SubTree>
    <SubTree ID="WaitForInteractionEnd"/>
  </TreeNodesModel>
</root>
